"""The disc's outline around a contrast peak, and its centre: the pixels above a level
between the ring's gray and the disc's white, opened (tape is thinner than the kernel), the
piece at the peak; its centre weighted by how far each pixel is above that level (any weight
that grows with the gray keeps a blurred disc's centre where it was)."""

from __future__ import annotations

import functools
import math
from typing import NamedTuple

import cv2
import numpy as np

OUTLINE_LEVEL = 0.65  # of the way from the ring's gray to the disc's white
CIRCLE_RADII = 1.15  # the centroid is refined inside this many disc radii of itself
WINDOW_RADII = 1.7  # the outline is looked for this far round the peak, in disc radii (half
# the side of the detector's contrast ring, `detect_disc.OUTER_SIDE`: a disc's reach)
_SQUARE_3 = np.ones((3, 3), np.uint8)


class Outline(NamedTuple):
    """A disc-like piece: centre (u, v) [image pixels], area [px], fill of its bounding box,
    aspect (long side over short)."""

    u: float
    v: float
    area_px: float
    fill: float
    aspect: float


class _Piece(NamedTuple):
    """The piece at the peak: its labels' window and its bounding box in that window."""

    labels: np.ndarray
    label: int
    left: int
    top: int
    width: int
    height: int
    area_px: float


def odd_size(value: float) -> int:
    """`value` rounded to an odd kernel size of at least 3."""
    return max(3, round(value) | 1)


def outline(
    frame: np.ndarray, px: int, py: int, bright: float, dark: float, radius: float
) -> Outline | None:
    """The disc around the contrast peak (px, py) of `frame`, whose inner box reads `bright`
    and ring `dark` (a disc of `radius` px); None when the piece there runs on past a disc's
    reach (a border or the tape) or holds no weight."""
    half = math.ceil(WINDOW_RADII * radius)
    height, width = frame.shape
    wx0, wy0 = max(0, px - half), max(0, py - half)
    window = frame[wy0 : min(height, py + half + 1), wx0 : min(width, px + half + 1)]
    white = bright  # the inner box lies inside the disc: its mean is the disc's white
    level = dark + OUTLINE_LEVEL * (white - dark)
    piece = _piece_at(window, px - wx0, py - wy0, level, radius)
    if piece is None:
        return None
    rows, cols = window.shape
    right, bottom = piece.left + piece.width, piece.top + piece.height
    if (
        (piece.left == 0 and wx0 > 0) or (piece.top == 0 and wy0 > 0)
        or (right == cols and wx0 + cols < width) or (bottom == rows and wy0 + rows < height)
    ):  # fmt: skip
        return None  # it runs on past a disc's reach: a border or the tape, not the disc
    centre = _weighted_centre(window, (wx0, wy0), piece, level, white, radius)
    if centre is None:
        return None
    w, h = float(piece.width), float(piece.height)
    return Outline(*centre, piece.area_px, piece.area_px / (w * h), max(w, h) / max(min(w, h), 1.0))


@functools.lru_cache(maxsize=8)
def _round_kernel(size: int) -> np.ndarray:
    """An elliptical structuring element `size` pixels across."""
    return np.asarray(cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (size, size)), np.uint8)


def _piece_at(window: np.ndarray, cx: int, cy: int, level: float, radius: float) -> _Piece | None:
    """The opened piece at least `level` bright at (cx, cy) of `window` (the largest, when
    the peak fell between pieces); None when there is none."""
    # a pixel is at least `level` when it is above the whole number just below it
    mask = cv2.threshold(window, math.ceil(level) - 1, 1, cv2.THRESH_BINARY)[1]
    kernel = _round_kernel(odd_size(radius * 0.8))  # wider than tape and a 2x4 border above
    mask = np.asarray(cv2.morphologyEx(mask, cv2.MORPH_OPEN, kernel), np.uint8)
    count, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    if count < 2:
        return None
    label = int(labels[cy, cx])
    if label == 0:  # the peak fell between pieces: take the largest
        label = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
    left, top, width, height, area = (int(x) for x in stats[label])
    return _Piece(labels, label, left, top, width, height, float(area))


def _weighted_centre(
    window: np.ndarray,
    origin: tuple[int, int],
    piece: _Piece,
    level: float,
    white: float,
    radius: float,
) -> tuple[float, float] | None:
    """The piece's centre in the frame [px] (`window` starts at `origin` there), each pixel
    weighted by how far it is above `level` (0 at it, 1 at `white`), then again inside a
    disc-sized circle round that centre (tape touching the disc's edge drops out)."""
    rows, cols = window.shape
    # the piece and a pixel round it (what the dilation can reach): the weights are 0 elsewhere
    bx0, by0 = max(0, piece.left - 1), max(0, piece.top - 1)
    bx1 = min(cols, piece.left + piece.width + 1)
    by1 = min(rows, piece.top + piece.height + 1)
    inside = np.equal(piece.labels[by0:by1, bx0:bx1], piece.label).view(np.uint8)  # 0 or 1
    grown = cv2.dilate(inside, _SQUARE_3)
    weights = window[by0:by1, bx0:bx1].astype(np.float32)
    weights -= level
    weights *= 1.0 / max(white - level, 1.0)
    cv2.max(weights, 0.0, dst=weights)  # clipped to 0..1 (np.clip's wrapper costs more)
    cv2.min(weights, 1.0, dst=weights)
    weights *= grown
    moments = cv2.moments(weights)
    if moments["m00"] <= 0:
        return None
    u, v = moments["m10"] / moments["m00"], moments["m01"] / moments["m00"]
    circle = np.zeros(weights.shape, np.uint8)
    cv2.circle(circle, (round(u * 16), round(v * 16)), round(CIRCLE_RADII * radius * 16), 1, -1,
               shift=4)  # fmt: skip
    weights *= circle
    moments = cv2.moments(weights)
    if moments["m00"] <= 0:
        return None
    u, v = moments["m10"] / moments["m00"], moments["m01"] / moments["m00"]
    return origin[0] + bx0 + u, origin[1] + by0 + v
