"""How far a fitted grid can be trusted: the homography fitted to all the crossings against
the one fitted to the inner crossings alone.

The outer tape lines run beside the maze's border, whose bright edge a blurred or coarse
frame merges with them, and on a small maze they are a large share of the crossings. When
they pull the fit, the two homographies part, and the grid is off by as much or more (on the
twin's 6x6 mazes through a 320x240 camera: fits 0.14-0.22 cells apart, 0.18-0.44 cells off
its projection): near a cell border a robot would be placed in the wrong cell, so calibration
refuses it. A fit that is off everywhere alike (every crossing traced a third of a cell
wrong) keeps its two homographies together: other checks must see that one.
"""

from __future__ import annotations

import cv2
import numpy as np

from mazelab.vision.grid_view import CalibrationError

MAX_INNER_GAP_CELLS = 0.1  # the two fits may part by this much at worst
MIN_INNER_CROSSINGS = 9  # fewer inner crossings tell nothing (a 3x3 maze has 4)


def inner_fit_gap_cells(
    floor_pts: np.ndarray, ideal_pts: np.ndarray, homography: np.ndarray, rows: int, cols: int
) -> float | None:
    """How far [cells], at worst over the grid's crossings, the homography fitted to the
    inner crossings of `floor_pts` → `ideal_pts` alone puts them from `homography`; None
    with fewer than MIN_INNER_CROSSINGS inner crossings."""
    x, y = floor_pts[:, 0], floor_pts[:, 1]
    inner = (x > 0.5) & (x < cols - 0.5) & (y > 0.5) & (y < rows - 0.5)
    if np.count_nonzero(inner) < MIN_INNER_CROSSINGS:
        return None
    fitted, _ = cv2.findHomography(floor_pts[inner], ideal_pts[inner], 0)
    if fitted is None:
        return None
    grid = np.array([(i, j) for j in range(rows + 1) for i in range(cols + 1)], np.float64)
    ahead = grid + np.array([1.0, 0.0])
    full, inner_only, step = (
        cv2.perspectiveTransform(points.reshape(-1, 1, 2), h).reshape(-1, 2)
        for points, h in ((grid, homography), (grid, fitted), (ahead, homography))
    )
    cell_px = np.linalg.norm(step - full, axis=1)
    return float(np.max(np.linalg.norm(inner_only - full, axis=1) / cell_px))


def check_inner_fit(
    floor_pts: np.ndarray, ideal_pts: np.ndarray, homography: np.ndarray, rows: int, cols: int
) -> float | None:
    """`inner_fit_gap_cells`; refuse a grid from which the inner crossings' own fit parts by
    more than MAX_INNER_GAP_CELLS."""
    gap = inner_fit_gap_cells(floor_pts, ideal_pts, homography, rows, cols)
    if gap is not None and gap > MAX_INNER_GAP_CELLS:
        raise CalibrationError(
            f"the grid fitted to all the tape and the grid fitted to its inner lines alone lie "
            f"up to {gap:.2f} cells apart (allowed: {MAX_INNER_GAP_CELLS}), so neither places "
            "the robot safely near a cell border: too few pixels a cell, or the border's edge "
            "merged with the outer tape; bring the camera closer or sharpen its focus"
        )
    return gap
