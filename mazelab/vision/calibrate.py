"""Calibration from the image: find the grid of tape in a frame, the lens and the homography.

It uses only the pixels (the lab's camera has no known matrix): the grid fitted to the tape
with the most crossings (`grid_fit`) must be all in view with its outer lines on the maze's
edge and square cells (`grid_view`), and lie where its inner crossings alone put it
(`grid_precision`); the maze's cubes then tell which way it lies
(`orientation`), and its inner lines between free cells must lie on the tape. A grid that
runs off the frame, or that is not the maze's, is refused in one line rather than fitted
shifted.
"""

from __future__ import annotations

import logging
from functools import partial
from typing import Any

import cv2
import numpy as np

from mazelab.maze.model import Maze
from mazelab.vision.camera_pose import camera_floor_point
from mazelab.vision.grid_fit import best_fit
from mazelab.vision.grid_precision import check_inner_fit
from mazelab.vision.grid_trace import GridModel, crossings
from mazelab.vision.grid_view import CalibrationError, check_in_view, check_lines_on_tape
from mazelab.vision.lens import Lens
from mazelab.vision.orientation import WayUnknownError, orientation
from mazelab.vision.types import AS_MAPPED, CAMERA_HEIGHT_M, DISC_HEIGHT_M, Calibration

log = logging.getLogger(__name__)


def calibrate(
    frame: np.ndarray,
    rows: int,
    cols: int,
    cell_size_m: float,
    *,
    camera_height_m: float = CAMERA_HEIGHT_M,
    disc_height_m: float = DISC_HEIGHT_M,
    lens: bool = True,
    blocked: np.ndarray | None = None,
) -> Calibration:
    """Find the rows × cols grid of tape in an 8-bit gray frame (and, with `lens`, the
    radial distortion); raise CalibrationError, in one line, if it is not all in view. Given
    the maze's cubes (`blocked`, rows × cols booleans), the grid is turned or mirrored to
    match them when the frame shows the maze so (`orientation`); a maze that is not square
    is also looked for turned 90° (cols × rows cells) when the frame refuses it as mapped."""
    if frame.ndim != 2 or frame.dtype != np.uint8:
        raise CalibrationError(f"expected an 8-bit gray frame, got {frame.dtype} {frame.shape}")
    fit = partial(
        _calibrated, frame, cell_size_m=cell_size_m, camera_height_m=camera_height_m,
        disc_height_m=disc_height_m, lens=lens,
        blocked=np.zeros((rows, cols), bool) if blocked is None else blocked,
    )  # fmt: skip
    try:
        return fit((rows, cols))
    except CalibrationError as refused:
        if rows == cols:
            raise
        try:  # a grid fitted as mapped to a turned maze's tape is refused as not the maze
            calibration = fit((cols, rows))
        except WayUnknownError:
            raise
        except CalibrationError:
            raise refused from None
        log.info("the tape shows %d rows of %d cells: the maze turned 90°", cols, rows)
        return calibration


def _calibrated(
    frame: np.ndarray,
    fitted: tuple[int, int],
    *,
    cell_size_m: float,
    camera_height_m: float,
    disc_height_m: float,
    lens: bool,
    blocked: np.ndarray,
) -> Calibration:
    """`calibrate`, the grid fitted as `fitted` (rows, cols) cells: the map's shape, or for
    a maze turned 90° its cols × rows."""
    height, width = frame.shape
    model, lines, inliers, mask = best_fit(frame, *fitted, Lens.for_image(width, height), lens)
    floor_pts, ideal_pts = crossings(lines, model.lens)
    fp, ip = floor_pts[inliers], ideal_pts[inliers]
    homography, _ = cv2.findHomography(fp, ip, 0)
    model = GridModel(homography, model.lens)
    check_in_view(frame, model, mask, *fitted)
    gap = check_inner_fit(fp, ip, homography, *fitted)
    way, (a, t) = orientation(frame, model, blocked, fitted)
    if way != AS_MAPPED:  # the crossings on the map's floor: the grid as the maze lies
        fp = (fp.astype(np.float64) @ a.T + t).astype(np.float32)
        homography, _ = cv2.findHomography(fp, ip, 0)
        model = GridModel(homography, model.lens)
    on_tape = check_lines_on_tape(frame, model, blocked)
    projected = cv2.perspectiveTransform(fp.reshape(-1, 1, 2), homography).reshape(-1, 2)
    rms = float(np.sqrt(np.mean(np.sum((projected - ip) ** 2, axis=1))))
    nadir = camera_floor_point(homography, (width, height), cell_size_m, camera_height_m)
    log.info(
        "calibrated on %d crossings, rms %.3f px, lens k1 %.4f k2 %.4f, nadir %s, lines on "
        "tape %s, inner fit %s cells apart", len(fp), rms, model.lens.k1, model.lens.k2, nadir,
        on_tape, gap,
    )  # fmt: skip
    rows, cols = blocked.shape
    return Calibration(
        rows=rows,
        cols=cols,
        cell_size_m=cell_size_m,
        floor_to_image=homography,
        image_size=(width, height),
        camera_height_m=camera_height_m,
        disc_height_m=disc_height_m,
        rms_px=rms,
        points=len(fp),
        lens=model.lens,
        camera_floor_xy=nadir,
        seen_as=way,
        lines_on_tape=on_tape,
        inner_fit_gap_cells=gap,
    )


def calibrate_for_maze(frame: np.ndarray, maze: Maze, **kwargs: Any) -> Calibration:
    """`calibrate` with the maze's size and cubes."""
    return calibrate(
        frame, maze.rows, maze.cols, maze.cell_size_m, blocked=blocked_cells(maze), **kwargs
    )


def blocked_cells(maze: Maze) -> np.ndarray:
    """The maze's cubes as a rows × cols boolean array."""
    blocked = np.zeros((maze.rows, maze.cols), bool)
    for row, col in maze.obstacle_cells:
        blocked[row, col] = True
    return blocked
