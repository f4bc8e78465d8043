"""The runs' detector: the disc by its local contrast, sized where it stands, with a
confidence the loop can trust.

Uneven light, vignetting and flicker scale the disc and its surroundings alike, so the disc
is looked for by the ratio of a box inside it to the ring around it (box filters, any
lighting); its outline is the half-way level between the two, found around the peak; its
centre the weighted centroid of that outline. The confidence multiplies what a disc must be —
much brighter than its surroundings, the area the calibration predicts at that place in the
image, round, alone (no second candidate nearly as good), and not on a cell border (within
the detector's error of one) — and a detection the loop should not trust is reported as not
found: a wrong cell is worse than none.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator
from typing import NamedTuple

import cv2
import numpy as np

from mazelab.vision.disc_outline import odd_size, outline
from mazelab.vision.types import DISC_AHEAD_M, Calibration, Detection

TRUSTED_CONFIDENCE = 0.5  # below this a detection is reported as not found
INNER_SIDE = 1.2  # box sides in disc radii: inside the disc,
MIDDLE_SIDE = 2.4  # clear of it,
OUTER_SIDE = 3.4  # and the ring's outer edge
CONTRAST_FLOOR = 0.3  # contrast of the box against the ring: no disc below this,
CONTRAST_FULL = 0.55  # full marks above this (tape crossings reach about 0.5)
BRIGHT_SHARE = 0.6  # a candidate's inner box is at least this share of the brightest one
MARGIN_NONE_CELLS = 0.01  # a disc this near a cell border could be either side: not trusted
MARGIN_FULL_CELLS = 0.04  # (the detector's errors on twin frames stay below 0.03 cells) —
HEADED_MARGIN_NONE_CELLS = 0.008  # or, with the robot's heading given and the disc's lean
HEADED_MARGIN_FULL_CELLS = 0.018  # removed, below 0.015 cells
HALF_RES_ABOVE_PX = 80  # larger regions are searched at half resolution first
CANDIDATES = 3  # the best few peaks are outlined and rated; the best must stand out
_NO_DISC = np.float32(-1.0)  # the score where no disc's centre can be


def contrast_map(
    pixels: np.ndarray, radius_px: float, black: float = 0.0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(contrast, inner mean, ring mean) per pixel for a disc of `radius_px` centred there:
    contrast = (inner − ring) / (inner − black), unchanged by the light's gain and offset."""
    a, b, c = (
        odd_size(radius_px * INNER_SIDE),
        odd_size(radius_px * MIDDLE_SIDE),
        odd_size(radius_px * OUTER_SIDE),
    )
    edge = cv2.BORDER_REFLECT
    inner = cv2.boxFilter(pixels, cv2.CV_32F, (a, a), borderType=edge)
    middle = cv2.boxFilter(pixels, cv2.CV_32F, (b, b), normalize=False, borderType=edge)
    ring = cv2.boxFilter(pixels, cv2.CV_32F, (c, c), normalize=False, borderType=edge)
    np.subtract(ring, middle, out=ring)  # in place: each temporary costs a call and a pass
    np.multiply(ring, 1.0 / float(c * c - b * b), out=ring)
    contrast = np.subtract(inner, black, out=middle)
    np.maximum(contrast, 0.0, out=contrast)
    contrast += 10.0
    np.divide(inner - ring, contrast, out=contrast)
    return contrast, inner, ring


def detect_disc(
    frame: np.ndarray,
    calibration: Calibration,
    region: tuple[int, int, int, int] | None = None,
    trusted: float = TRUSTED_CONFIDENCE,
    heading_rad: float | None = None,
    disc_ahead_m: float = DISC_AHEAD_M,
) -> Detection:
    """The disc in `region` (x0, x1, y0, y1; default where a disc on the grid can appear),
    or not found — also when the best candidate's confidence is below `trusted`. Given the
    robot's heading (yaw [rad], counter-clockwise from east), the cell is the one under the
    robot's centre, `disc_ahead_m` behind the disc, and the border margin is narrower."""
    if cv2.getNumThreads() == 1:  # a run holds it there: no context manager to pay for
        return _detect(frame, calibration, region, trusted, heading_rad, disc_ahead_m)
    with one_opencv_thread():
        return _detect(frame, calibration, region, trusted, heading_rad, disc_ahead_m)


@contextlib.contextmanager
def one_opencv_thread() -> Iterator[None]:
    """OpenCV on one thread meanwhile: on windows this small its thread pool costs more than
    it saves (a tracking look 0.93 -> 0.68 ms, a whole-grid search 2.8 -> 2.3 ms). Changing
    the count costs too (the pool is rebuilt: about 0.45 ms when frames are worked on between
    looks), so a run holds it at one for its whole loop and each look then changes nothing."""
    threads = cv2.getNumThreads()
    if threads == 1:
        yield
        return
    cv2.setNumThreads(1)
    try:
        yield
    finally:
        cv2.setNumThreads(threads)


class _Candidate(NamedTuple):
    """A rated disc-like piece: its rating, centre (u, v) [px] and floor point [cells]."""

    quality: float
    u: float
    v: float
    floor: tuple[float, float]


def _detect(
    frame: np.ndarray,
    calibration: Calibration,
    region: tuple[int, int, int, int] | None,
    trusted: float,
    heading_rad: float | None,
    disc_ahead_m: float,
) -> Detection:
    x0, x1, y0, y1 = calibration.search_region() if region is None else region
    pixels = frame[y0:y1, x0:x1]
    radius = calibration.disc_radius_px()
    if pixels.shape[0] < 2 * radius or pixels.shape[1] < 2 * radius:
        return Detection.not_found()
    step = 2 if min(pixels.shape) > HALF_RES_ABOVE_PX and radius >= 6 else 1
    scores, inner, ring = _score_map(pixels, calibration, radius, step, (x0, y0))
    rated = _rated(frame, calibration, (scores, inner, ring), step, (x0, y0), pixels.shape)
    if not rated:
        return Detection.not_found()
    return _verdict(rated, calibration, trusted, heading_rad, disc_ahead_m)


def _score_map(
    pixels: np.ndarray, calibration: Calibration, radius: float, step: int, origin: tuple[int, int]
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(scores, inner mean, ring mean) at 1/`step` resolution over `pixels` (whose first
    pixel is `origin` in the frame): the contrast where a disc's centre can be and the inner
    box is disc-bright, −1 elsewhere."""
    coarse = pixels if step == 1 else cv2.resize(
        pixels, (pixels.shape[1] // 2, pixels.shape[0] // 2), interpolation=cv2.INTER_LINEAR
    )  # fmt: skip
    sample = coarse[::4, ::4].flatten()  # a copy, partitioned in place
    sample.partition(sample.size // 50)
    black = float(sample[sample.size // 50])  # the 2nd percentile
    contrast, inner, ring = contrast_map(coarse, radius / step, black)
    # only disc-bright candidates: a tape crossing between dark cubes has contrast too
    # a border's corner outside the grid is bright and disc-sized too: only over the grid
    x0, y0 = origin
    on_grid = calibration.disc_on_grid_sampled(step, y0, x0)[: coarse.shape[0], : coarse.shape[1]]
    brightest = cv2.minMaxLoc(inner, mask=on_grid)[1]  # 0 with no pixel on the grid
    candidate = np.greater_equal(inner, BRIGHT_SHARE * brightest).view(np.uint8)
    cv2.bitwise_and(candidate, on_grid, dst=candidate)  # 1 where both
    return np.where(candidate, contrast, _NO_DISC), inner, ring


def _rated(
    frame: np.ndarray,
    calibration: Calibration,
    maps: tuple[np.ndarray, np.ndarray, np.ndarray],
    step: int,
    origin: tuple[int, int],
    shape: tuple[int, ...],
) -> list[_Candidate]:
    """The best few peaks of the score map (of the `shape` pixels from `origin` on, at
    1/`step` resolution), outlined in the whole frame and rated, until one can no longer beat
    the best nor make it doubtful."""
    scores, inner, ring = maps
    x0, y0 = origin
    radius = calibration.disc_radius_px()
    rated: list[_Candidate] = []
    for cy, cx in _peaks(scores, radius / step, CANDIDATES):
        bound = _ramp(float(scores[cy, cx]), CONTRAST_FLOOR, CONTRAST_FULL)
        if rated and bound <= max(r.quality for r in rated) - 0.3:
            break  # neither better than the best nor close enough to make it doubtful
        px = min(cx * step + step // 2, shape[1] - 1)
        py = min(cy * step + step // 2, shape[0] - 1)
        bright, dark = float(inner[cy, cx]), float(ring[cy, cx])
        # outlined in the whole frame: a piece that runs on past the region's edge is seen to
        found = outline(frame, x0 + px, y0 + py, bright, dark, radius)
        if found is None:
            continue
        floor = calibration.disc_floor_point(found.u, found.v)
        expected = math.pi * calibration.disc_radius_px_at(*floor) ** 2
        quality = (
            _ramp(float(scores[cy, cx]), CONTRAST_FLOOR, CONTRAST_FULL)
            * (1.0 - _ramp(abs(found.area_px / expected - 1.0), 0.25, 0.7))
            * (1.0 - _ramp(abs(found.fill - math.pi / 4), 0.1, 0.3))
            * (1.0 - _ramp(found.aspect - 1.0, 0.3, 0.8))
        )
        rated.append(_Candidate(quality, found.u, found.v, floor))
    return rated


def _verdict(
    rated: list[_Candidate],
    calibration: Calibration,
    trusted: float,
    heading_rad: float | None,
    disc_ahead_m: float,
) -> Detection:
    """The best candidate, trusted or reported as not found: its confidence is its rating,
    how far it stands out from the second and how far it is from a cell border."""
    rated.sort(key=lambda r: -r.quality)
    quality, u, v, floor = rated[0]
    second = rated[1].quality if len(rated) > 1 else 0.0
    margin = (MARGIN_NONE_CELLS, MARGIN_FULL_CELLS)
    if heading_rad is not None:
        floor = axle_floor_point(floor, calibration.cell_size_m, heading_rad, disc_ahead_m)
        margin = (HEADED_MARGIN_NONE_CELLS, HEADED_MARGIN_FULL_CELLS)
    confidence = (
        quality
        * _ramp(quality - second, 0.1, 0.3)  # alone: no other candidate nearly as disc-like
        * _ramp(border_margin(floor), *margin)
    )
    if confidence < trusted:
        return Detection(False, u, v, None, confidence)
    return Detection(True, u, v, calibration.cell_at_floor(*floor), confidence)


def axle_floor_point(
    disc_floor: tuple[float, float],
    cell_size_m: float,
    heading_rad: float,
    disc_ahead_m: float = DISC_AHEAD_M,
) -> tuple[float, float]:
    """The floor point [cells: x east, y south] under the robot's axle, given the disc's and
    the robot's heading (yaw [rad], counter-clockwise from east): the disc stands
    `disc_ahead_m` ahead of the axle (negative: behind)."""
    ahead_cells = disc_ahead_m / cell_size_m
    x, y = disc_floor
    return x - ahead_cells * math.cos(heading_rad), y + ahead_cells * math.sin(heading_rad)


def _peaks(scores: np.ndarray, radius: float, count: int) -> Iterator[tuple[int, int]]:
    """Up to `count` best positions at least two radii apart, each above CONTRAST_FLOOR, best
    first (found as they are asked for: a caller that stops early pays for no more)."""
    work = scores
    reach = math.ceil(2 * radius)
    for k in range(count):
        _, best, _, (cx, cy) = cv2.minMaxLoc(work)  # the first best in row order, as argmax
        if best < CONTRAST_FLOOR:
            return
        yield cy, cx
        if k + 1 < count:
            work = work if work is not scores else scores.copy()
            work[max(0, cy - reach) : cy + reach + 1, max(0, cx - reach) : cx + reach + 1] = -1.0


def border_margin(floor: tuple[float, float]) -> float:
    """Distance [cells] from a floor point to the nearest cell border."""
    x, y = floor
    return min(abs(x - round(x)), abs(y - round(y)))


def _ramp(value: float, low: float, high: float) -> float:
    """0 at or below `low`, 1 at or above `high`, linear between."""
    return min(1.0, max(0.0, (value - low) / (high - low)))
