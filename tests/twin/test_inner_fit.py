"""A small maze through a coarse camera: the border's edge pulls the outer tape lines, the
grid fitted to every crossing lies off the twin's own projection, and calibration refuses
it because the inner crossings' own fit parts from it; a sharper camera calibrates."""

from __future__ import annotations

import dataclasses

import cv2
import numpy as np
import pytest

from mazelab.directions import Direction
from mazelab.maze.io import load_maze
from mazelab.vision import grid_fit
from mazelab.vision.calibrate import calibrate_for_maze
from mazelab.vision.camera_profile import load_camera_profile
from mazelab.vision.grid_precision import MAX_INNER_GAP_CELLS, inner_fit_gap_cells
from mazelab.vision.grid_trace import GridModel, crossings
from mazelab.vision.grid_view import CalibrationError
from mazelab.vision.lens import Lens
from mazelab.vision.locator import RobotLocator
from twin.world import TwinConfig, TwinWorld

MAZE = load_maze("lab-6x6-6")


def first_frame(profile_name: str, seed: int, lens: bool = True) -> tuple[np.ndarray, TwinWorld]:
    """The first frame of the maze through a bundled camera (without its lens: k1 = k2 = 0),
    and the world, still open."""
    profile = load_camera_profile(profile_name)
    if not lens:
        profile = dataclasses.replace(profile, k1=0.0, k2=0.0)
    world = TwinWorld(MAZE, TwinConfig(seed=seed, camera=profile))
    return world.camera_frame(), world


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_small_maze_through_the_poor_camera_is_refused(seed: int) -> None:
    # 13 px a cell, blurred: until 0.14.1 it calibrated 0.19-0.22 cells off at worst, and
    # 7% of robots placed off their cell centre were found in a neighbouring cell
    frame, world = first_frame("poor", seed)
    world.close()
    with pytest.raises(CalibrationError, match="fitted to its inner lines alone lie up to") as no:
        calibrate_for_maze(frame, MAZE)
    assert f"(allowed: {MAX_INNER_GAP_CELLS})" in str(no.value)
    assert "\n" not in str(no.value)


@pytest.mark.slow
def test_the_grid_refused_is_off_where_the_twin_draws_it() -> None:
    # without the lens the twin's own projection is the truth: the fit to every crossing is
    # off by more than the check allows, and the check sees it
    frame, world = first_frame("poor", 0, lens=False)
    try:
        fit = grid_fit.best_fit(frame, MAZE.rows, MAZE.cols, Lens.for_image(320, 240), True)
        floor, ideal = crossings(fit.lines, fit.model.lens)
        floor, ideal = floor[fit.inliers], ideal[fit.inliers]
        homography, _ = cv2.findHomography(floor, ideal, 0)
        corners = np.array(
            [(x, y) for y in range(MAZE.rows + 1) for x in range(MAZE.cols + 1)], np.float64
        )
        size = MAZE.cell_size_m
        on_floor = np.column_stack(
            [
                corners[:, 0] * size - MAZE.width_m / 2,
                MAZE.height_m / 2 - corners[:, 1] * size,
                np.zeros(len(corners)),
            ]
        )
        truth = world.camera.project_to_frame(on_floor)
    finally:
        world.close()
    cell_px = float(np.linalg.norm(truth[1] - truth[0]))
    fitted = GridModel(homography, fit.model.lens).to_image(corners)
    off_cells = float(np.linalg.norm(fitted - truth, axis=1).max()) / cell_px
    assert off_cells > 0.15, f"the fit to every crossing is only {off_cells:.3f} cells off"
    gap = inner_fit_gap_cells(floor, ideal, homography, MAZE.rows, MAZE.cols)
    assert gap is not None
    assert gap > MAX_INNER_GAP_CELLS, f"{off_cells:.2f} cells off, yet the fits part by {gap}"


@pytest.mark.slow
@pytest.mark.parametrize("profile", ["ideal", "webcam"])
def test_the_small_maze_through_a_sharper_camera_calibrates(profile: str) -> None:
    frame, world = first_frame(profile, 0)
    rng = np.random.default_rng(3)
    free = [c for c in np.ndindex(MAZE.rows, MAZE.cols) if MAZE.is_free(c)]
    seen = []
    try:
        locator = RobotLocator.for_maze(MAZE)
        calibration = locator.calibrate([frame])
        for _ in range(8):
            heading = Direction(int(rng.integers(4)))
            world.place_robot(free[int(rng.integers(len(free)))], heading)
            found = locator.locate(world.camera_frame(), heading_rad=heading.yaw_rad)
            seen.append((world.true_cell(), found.cell if found.found else None))
    finally:
        world.close()
    gap = calibration.inner_fit_gap_cells
    assert gap is not None
    assert gap <= MAX_INNER_GAP_CELLS / 2, f"{profile}: the fits part by {gap:.3f} cells"
    assert all(truth == cell for truth, cell in seen), f"{profile}: (true, found) {seen}"
