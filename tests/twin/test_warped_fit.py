"""A grid fit warped onto the tape, on a twin frame: its crossings agree with the tape where
they were traced, it passes for the maze's outline, and the inner lines' tape refuses it."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from mazelab.maze.io import load_maze
from mazelab.vision import grid_fit
from mazelab.vision.calibrate import blocked_cells, calibrate_for_maze
from mazelab.vision.camera_profile import CameraProfile
from mazelab.vision.grid_trace import GridModel, crossings
from mazelab.vision.grid_view import (
    MIN_ON_TAPE,
    CalibrationError,
    check_lines_on_tape,
    on_tape_share,
)
from mazelab.vision.lens import Lens
from twin.world import TwinConfig, TwinWorld

# a 320x240 webcam tilted 6° east through blur, uneven light, a lens and JPEG: the whole
# maze in view (bench.vision's sweep)
WEBCAM = CameraProfile(
    width_px=320, height_px=240, supersample=2, blur_px=1.5, gradient=0.2, vignetting=0.15,
    k1=-0.1, noise_counts=3, jpeg_quality=80, tilt_deg=6, tilt_toward_deg=90,
)  # fmt: skip


def warped_fit(frame: np.ndarray, rows: int, cols: int) -> GridModel:
    """The grid fitted from the hull of the largest tape piece alone (a guess calibration
    does not make), refitted on its inlying crossings as calibration does."""
    weights, mask, level = grid_fit._tape_weights(frame, grid_fit.tape_kernels_px(320)[0])
    _, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    largest = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
    hull_guess = grid_fit._outline_guesses(labels, [largest])[-1]
    fitted = grid_fit._fit(weights, level, hull_guess, rows, cols, Lens.for_image(320, 240), True)
    assert fitted is not None, "no fit from the largest piece's hull"
    model, lines, inliers = fitted
    floor, ideal = crossings(lines, model.lens)
    homography, _ = cv2.findHomography(floor[inliers], ideal[inliers], 0)
    return GridModel(homography, model.lens)


@pytest.mark.slow
def test_a_grid_warped_onto_the_tape_is_refused_by_its_inner_lines() -> None:
    maze = load_maze("lab-15x15")
    world = TwinWorld(maze, TwinConfig(seed=0, camera=WEBCAM))
    try:
        frame = world.camera_frame()
    finally:
        world.close()
    blocked = blocked_cells(maze)
    calibration = calibrate_for_maze(frame, maze)  # the true grid (its accuracy: other tests)
    true_model = GridModel(calibration.floor_to_image, calibration.lens)
    warped = warped_fit(frame, maze.rows, maze.cols)
    corners = np.array([(x, y) for x in range(maze.cols + 1) for y in range(maze.rows + 1)], float)
    off_px = np.linalg.norm(warped.to_image(corners) - true_model.to_image(corners), axis=1)
    off_cells = float(off_px.max()) / calibration.pixels_per_cell()
    assert off_cells >= 1.0, f"the hull's fit is only {off_cells:.2f} cells off: not warped"
    true_share = on_tape_share(frame, true_model, blocked)
    warped_share = on_tape_share(frame, warped, blocked)
    assert true_share is not None
    assert true_share >= 0.9, f"the true grid's inner lines show tape along only {true_share}"
    assert warped_share is not None
    assert warped_share < MIN_ON_TAPE, f"warped by {off_cells:.2f} cells, on tape {warped_share}"
    with pytest.raises(CalibrationError, match="inner lines lie on the tape along only"):
        check_lines_on_tape(frame, warped, blocked)
