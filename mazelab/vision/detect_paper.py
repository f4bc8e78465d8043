"""The paper's detector (§3.2): scan every sixth pixel; a white one whose four surrounding
pixels are white too is the robot's disc.

The paper relays where the hit is; a cell needs the disc's centre, so the same five-pixel
test is applied to the pixels around the hit and the centre is the mean of those that pass.
"""

from __future__ import annotations

import math

import numpy as np

from mazelab.vision.types import Calibration, Detection, white_threshold

STRIDE_PX = 6


def _passes(bright: np.ndarray, offset: int) -> np.ndarray:
    """Pixels that are white with their four diagonal neighbours at `offset` (a 2-D mask the
    size of `bright` minus the border)."""
    d = offset
    core = bright[d:-d, d:-d]
    passes: np.ndarray = (
        core
        & bright[: -2 * d, : -2 * d]
        & bright[: -2 * d, 2 * d :]
        & bright[2 * d :, : -2 * d]
        & bright[2 * d :, 2 * d :]
    )
    return passes


def detect_paper(
    frame: np.ndarray, calibration: Calibration, white: float | None = None
) -> Detection:
    """The first five-pixel hit of a six-pixel raster scan, centred on the pixels that pass.

    `white` is the prescribed threshold (default: from this frame's floor and whites). The
    four surrounding pixels sit diagonally, a third of a disc radius away, so neither a 1-2 px
    tape line nor a tape crossing (both white too) passes: only something as wide as the disc
    does. Only where a disc on the grid can appear is scanned.
    """
    radius = calibration.disc_radius_px()
    # The pixels that pass form a disc of radius r − d√2; the six-pixel grid always lands in
    # it if that radius exceeds 6/√2, which fixes the neighbours' distance d.
    d = max(2, int((radius - STRIDE_PX / math.sqrt(2) - 0.3) / math.sqrt(2)))
    level = white_threshold(frame) if white is None else white
    height, width = frame.shape
    x0, x1, y0, y1 = calibration.search_region()
    x0, y0 = max(x0, d), max(y0, d)
    x1, y1 = min(x1, width - d), min(y1, height - d)
    bright = frame >= level
    ys, xs = np.nonzero(bright[y0:y1:STRIDE_PX, x0:x1:STRIDE_PX])
    for y_hit, x_hit in zip(ys * STRIDE_PX + y0, xs * STRIDE_PX + x0, strict=True):
        y, x = int(y_hit), int(x_hit)
        if not (
            bright[y - d, x - d]
            and bright[y - d, x + d]
            and bright[y + d, x - d]
            and bright[y + d, x + d]
        ):
            continue
        half = int(radius * 1.4) + d + 1
        wx0, wy0 = max(0, x - half), max(0, y - half)
        wx1, wy1 = min(width, x + half + 1), min(height, y + half + 1)
        window = _passes(bright[wy0:wy1, wx0:wx1], d)
        rows, cols = np.nonzero(window)
        if rows.size == 0:
            continue
        u = wx0 + d + float(cols.mean())
        v = wy0 + d + float(rows.mean())
        expected = math.pi * max(radius - d * math.sqrt(2), 1.0) ** 2
        confidence = float(min(1.0, rows.size / expected))
        return Detection(True, u, v, calibration.cell_of_disc(u, v), confidence)
    return Detection.not_found()
