"""Grids fitted to the tape of a frame: the tape found by a white top-hat, corner guesses
from its outline, every tape line traced in narrowing bands round each guess, the lens
estimated from the traced lines (straight on the floor) and a homography from their
crossings; `best_fit` keeps the fit with the most crossings that agree with it."""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import cv2
import numpy as np

from mazelab.vision.grid_trace import GridModel, TracedLine, crossings, trace_grid
from mazelab.vision.grid_view import MIN_PIECE_PX, CalibrationError
from mazelab.vision.lens import Lens, estimate_lens

TOPHAT_KERNEL_PX = 5  # wider than tape (1-2 px at 512x480), narrower than a 2x4 border
MIN_CROSSINGS = 12  # or every inner crossing of a small maze
MIN_TAPE_RESPONSE = 10.0  # gray levels above the surroundings: fainter is not tape
PIECE_SHARE_OF_LONGEST = 0.1  # tape pieces shorter than this share of the longest are specks
JOIN_CELLS = 2.0  # tape pieces this many cells apart (a cube between them) are one grid
BANDS_CELLS = (0.4, 0.3, 0.2, 0.2)  # half-width of the tracing band, pass by pass
SHARP_SHARE = 0.6  # a fit with this share of the inner crossings needs no wider top-hat


class GridFit(NamedTuple):
    """A grid fitted to the tape: its model, the traced lines, which of their crossings are
    inliers, and the tape mask it was found in."""

    model: GridModel
    lines: list[TracedLine]
    inliers: np.ndarray
    mask: np.ndarray


def best_fit(frame: np.ndarray, rows: int, cols: int, base_lens: Lens, lens: bool) -> GridFit:
    """The rows × cols grid fitted with the most inlying crossings to an 8-bit gray frame's
    tape (with `lens`, the radial distortion too): each top-hat size in turn, the wider ones
    only while the tape is too defocused for a sharp fit. CalibrationError when no fit is
    found."""
    found: list[GridFit] = []
    no_tape: CalibrationError | None = None
    sharp = SHARP_SHARE * max(4, (rows - 1) * (cols - 1))
    for size in tape_kernels_px(frame.shape[1]):
        tape = _tape_weights(frame, size)
        try:
            guesses = _corner_guesses(tape[1], rows, cols)
        except CalibrationError as exc:
            no_tape = exc
            continue
        found += _fits(tape, guesses, rows, cols, base_lens, lens)
        if found and _most_inliers(found).inliers.sum() >= sharp:
            break  # sharp enough: the wider top-hat is for defocused tape
    if not found:
        raise no_tape or CalibrationError(
            f"found too few tape crossings of {(rows + 1) * (cols + 1)} "
            f"(is it a {rows}x{cols} maze, and is the whole grid in view?)"
        )
    return _most_inliers(found)


def _most_inliers(fits: list[GridFit]) -> GridFit:
    """The fit with the most inlying crossings (the first of equals)."""
    return max(fits, key=lambda fit: int(fit.inliers.sum()))


def _fits(
    tape: tuple[np.ndarray, np.ndarray, float],
    guesses: list[np.ndarray],
    rows: int,
    cols: int,
    base_lens: Lens,
    lens: bool,
) -> list[GridFit]:
    """The fits from each corner guess on one top-hat's (weights, mask, level)."""
    weights, mask, level = tape
    fits = []
    for corners in guesses:
        fitted = _fit(weights, level, corners, rows, cols, base_lens, lens)
        if fitted is not None:
            fits.append(GridFit(*fitted, mask))
    return fits


def tape_kernels_px(width: int) -> tuple[int, ...]:
    """Top-hat sizes to try: one for sharp tape, one for tape a defocused lens spreads."""
    size = max(TOPHAT_KERNEL_PX, round(width / 100) | 1)
    return size, 2 * size + 1


def tape_response(frame: np.ndarray, size: int | None = None) -> np.ndarray:
    """Thin bright structures (tape lines) as a float image; wide bright areas suppressed."""
    size = size or tape_kernels_px(frame.shape[1])[0]
    kernel = cv2.getStructuringElement(cv2.MORPH_RECT, (size, size))
    response: np.ndarray = cv2.morphologyEx(frame, cv2.MORPH_TOPHAT, kernel).astype(np.float32)
    return response


def _tape_weights(frame: np.ndarray, size: int) -> tuple[np.ndarray, np.ndarray, float]:
    """(weights, mask, level): the top-hat over the local tape brightness (the brightest
    top-hat within about a cell, smoothed), so that light falling off across the image does
    not drop the dim side's tape; weights are that ratio where it passes the level."""
    response = tape_response(frame, size)
    side = max(9, round(frame.shape[1] / 12) | 1)
    local = cv2.blur(cv2.dilate(response, np.ones((side, side), np.uint8)), (side, side))
    top, typical = np.percentile(response, [99.9, 75])  # a small maze's tape is 0.5% of it
    ratio = response / np.maximum(local, max(8.0, 0.25 * float(top), 3.0 * float(typical)))
    scaled = np.clip(ratio * 255, 0, 255).astype(np.uint8)
    otsu = float(cv2.threshold(scaled, 0, 255, cv2.THRESH_OTSU)[0]) / 255
    level = max(0.3, otsu)
    tape = (ratio >= level) & (response >= MIN_TAPE_RESPONSE)
    mask = tape.astype(np.uint8)
    weights: np.ndarray = np.where(tape, ratio, 0.0).astype(np.float64)
    return weights, mask, level


def _order(quad: np.ndarray) -> np.ndarray:
    centre = quad.mean(axis=0)
    ordered = sorted(quad, key=lambda p: np.arctan2(p[1] - centre[1], p[0] - centre[0]))
    # image y grows downward: atan2 order from −π is NW(−135°), NE(−45°), SE(45°), SW(135°)
    return np.array(ordered, dtype=np.float64)


def _corner_guesses(mask: np.ndarray, rows: int, cols: int) -> list[np.ndarray]:
    """Candidate outer corners (NW, NE, SE, SW) of the tape: of every thin bright component
    longer than a speck (cubes cut the grid into pieces), and again of those joined to the
    largest (`_joined`) when that leaves some out — something thin and bright beyond the
    maze, a lit board edge, would stretch the first guess over the floor to it.

    The hull's quadrilateral follows perspective; the minimum-area rectangle survives a corner
    hidden by the robot or a cube. Both are tried; the refinement keeps the better.
    """
    count, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    pieces = [k for k in range(1, count) if stats[k, cv2.CC_STAT_AREA] >= MIN_PIECE_PX]
    if not pieces:
        raise CalibrationError("no tape grid in the frame (nothing bright and thin)")
    # a noisy sensor leaves specks past the speck size too: tape pieces are long, so keep
    # those at least a tenth of the longest (a piece's longer bounding-box side)
    reach = {k: max(stats[k, cv2.CC_STAT_WIDTH], stats[k, cv2.CC_STAT_HEIGHT]) for k in pieces}
    longest = max(reach.values())
    pieces = [k for k in pieces if reach[k] >= PIECE_SHARE_OF_LONGEST * longest]
    joined = _joined(pieces, stats, JOIN_CELLS * longest / max(rows, cols))
    guesses = []
    for chosen in [pieces] + ([joined] if len(joined) < len(pieces) else []):
        guesses += _outline_guesses(labels, chosen)
    return guesses


def _outline_guesses(labels: np.ndarray, chosen: list[int]) -> list[np.ndarray]:
    """The outer corners (NW, NE, SE, SW) of the `chosen` pieces of a label image: their
    minimum-area rectangle, and their hull's quadrilateral when it has four corners."""
    points = np.column_stack(np.nonzero(np.isin(labels, chosen))[::-1]).astype(np.float32)
    guesses = [_order(cv2.boxPoints(cv2.minAreaRect(points)))]
    hull = cv2.convexHull(points)
    quad = cv2.approxPolyDP(hull, 0.02 * cv2.arcLength(hull, True), True).reshape(-1, 2)
    if len(quad) == 4:
        guesses.append(_order(quad.astype(np.float64)))
    return guesses


def _joined(pieces: list[int], stats: np.ndarray, gap_px: float) -> list[int]:
    """The pieces reached from the largest through bounding boxes at most `gap_px` apart."""
    boxes = {
        k: (stats[k, 0], stats[k, 1], stats[k, 0] + stats[k, 2], stats[k, 1] + stats[k, 3])
        for k in pieces
    }

    def gap(a: int, b: int) -> float:
        (ax0, ay0, ax1, ay1), (bx0, by0, bx1, by1) = boxes[a], boxes[b]
        return float(max(bx0 - ax1, ax0 - bx1, by0 - ay1, ay0 - by1, 0))

    reached = [max(pieces, key=lambda k: stats[k, cv2.CC_STAT_AREA])]
    left = [k for k in pieces if k != reached[0]]
    grown = True
    while grown:
        near = [k for k in left if any(gap(k, r) <= gap_px for r in reached)]
        reached += near
        left = [k for k in left if k not in near]
        grown = bool(near)
    return sorted(reached)


def _fit(
    weights: np.ndarray,
    level: float,
    corners: np.ndarray,
    rows: int,
    cols: int,
    base_lens: Lens,
    with_lens: bool,
) -> tuple[GridModel, list[TracedLine], np.ndarray] | None:
    """Trace and refit from one corner guess; None if too few crossings show."""
    floor_corners = np.array([[0, 0], [cols, 0], [cols, rows], [0, rows]], dtype=np.float32)
    ideal = base_lens.undistort(corners).astype(np.float32)
    model = GridModel(cv2.getPerspectiveTransform(floor_corners, ideal), base_lens)
    cell_px = float(np.linalg.norm(corners[1] - corners[0])) / cols
    needed = min(MIN_CROSSINGS, max(4, (rows - 1) * (cols - 1)))
    result = None
    for band in BANDS_CELLS:
        lines = trace_grid(weights, model, rows, cols, max(2.0, cell_px * band), level)
        if with_lens and band < BANDS_CELLS[0]:
            model = GridModel(model.homography, estimate_lens(model.lens, _point_sets(lines)))
        floor_pts, ideal_pts = crossings(lines, model.lens)
        if len(floor_pts) < needed:
            return result
        fitted, inliers = cv2.findHomography(floor_pts, ideal_pts, cv2.RANSAC, 1.5)
        if fitted is None:
            return result
        model = GridModel(fitted, model.lens)
        result = (model, lines, inliers.ravel().astype(bool))
    return result


def _point_sets(lines: Sequence[TracedLine]) -> list[np.ndarray]:
    return [line.points for line in lines if len(line.points) >= 5]
