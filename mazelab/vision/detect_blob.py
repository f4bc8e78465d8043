"""A robust detector: threshold, open away the tape, keep the blob that is the disc."""

from __future__ import annotations

import math

import cv2
import numpy as np

from mazelab.vision.types import Calibration, Detection, white_threshold

MIN_AREA_SHARE = 0.35  # a disc half hidden still counts, with a low confidence
MAX_AREA_SHARE = 1.8


def detect_blob(
    frame: np.ndarray,
    calibration: Calibration,
    region: tuple[int, int, int, int] | None = None,
) -> Detection:
    """The disc: bright, round, of the size the camera height predicts, looked for in
    `region` (x0, x1, y0, y1; default the whole grid).

    An opening with a kernel wider than the tape removes the grid lines, which the disc can
    touch; the blobs left are labelled at half resolution, and the one whose area and fill
    fit a disc best wins. Its centre is the intensity-weighted centroid at full resolution
    (sub-pixel).
    """
    radius = calibration.disc_radius_px()
    expected_area = math.pi * radius * radius
    x0, x1, y0, y1 = calibration.search_region() if region is None else region
    pixels = frame[y0:y1, x0:x1]
    mask = (pixels >= white_threshold(frame if region is None else pixels)).astype(np.uint8)
    size = max(3, int(radius * 0.4)) | 1
    kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (size, size))
    opened = cv2.morphologyEx(mask, cv2.MORPH_OPEN, kernel)
    small = np.ascontiguousarray(opened[::2, ::2])
    count, _, stats, _ = cv2.connectedComponentsWithStats(small, connectivity=8)
    best: tuple[float, int] | None = None
    for label in range(1, count):
        area = 4.0 * float(stats[label, cv2.CC_STAT_AREA])
        share = area / expected_area
        if not MIN_AREA_SHARE <= share <= MAX_AREA_SHARE:
            continue
        w, h = 2 * stats[label, cv2.CC_STAT_WIDTH], 2 * stats[label, cv2.CC_STAT_HEIGHT]
        if max(w, h) > 2.4 * radius or min(w, h) < 0.6 * radius:
            continue
        fill = area / float(w * h)
        score = abs(1.0 - min(share, 1.0)) + abs(fill - math.pi / 4) * 2
        if best is None or score < best[0]:
            best = (score, label)
    if best is None:
        return Detection.not_found()
    label = best[1]
    bx, by = 2 * stats[label, cv2.CC_STAT_LEFT] - 2, 2 * stats[label, cv2.CC_STAT_TOP] - 2
    bw, bh = 2 * stats[label, cv2.CC_STAT_WIDTH] + 4, 2 * stats[label, cv2.CC_STAT_HEIGHT] + 4
    bx, by = max(0, bx), max(0, by)
    window = opened[by : by + bh, bx : bx + bw] * pixels[by : by + bh, bx : bx + bw].astype(
        np.float64
    )
    columns, rows = window.sum(axis=0), window.sum(axis=1)
    total = float(columns.sum())
    u = x0 + bx + float(columns @ np.arange(columns.size)) / total
    v = y0 + by + float(rows @ np.arange(rows.size)) / total
    area_share = float(np.count_nonzero(opened[by : by + bh, bx : bx + bw])) / expected_area
    confidence = max(0.0, min(1.0, area_share)) * max(0.0, 1.0 - best[0] / 2)
    return Detection(True, u, v, calibration.cell_of_disc(u, v), confidence)
