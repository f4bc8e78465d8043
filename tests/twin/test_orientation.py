"""A camera mounted turned, or a webcam that mirrors: calibration finds the way the frame
shows the maze from the tape its cubes hide, so every cell is found where the robot really
is (the oracle: the twin's true cell) — or it refuses, never a grid turned the wrong way."""

from __future__ import annotations

import json
import logging
import re
from collections.abc import Callable, Iterator
from pathlib import Path

import cv2
import numpy as np
import pytest

from mazelab.directions import Direction
from mazelab.maze.generate import random_maze
from mazelab.maze.io import load_maze
from mazelab.maze.model import Maze
from mazelab.runs.config import RunConfig
from mazelab.runs.launch import start_run
from mazelab.vision.calibrate import blocked_cells, calibrate, calibrate_for_maze
from mazelab.vision.camera_profile import load_camera_profile
from mazelab.vision.grid_view import MIN_ON_TAPE, CalibrationError
from mazelab.vision.locator import RobotLocator
from mazelab.vision.orientation import WayUnknownError, orientation, symmetries
from mazelab.vision.types import AS_MAPPED
from twin.world import TwinConfig, TwinWorld

Change = Callable[[np.ndarray], np.ndarray]
TURNS: dict[str, tuple[Change, str]] = {  # the frame changed so, and its name in the log
    "as mapped": (lambda f: f, AS_MAPPED),
    "turned 180": (lambda f: np.rot90(f, 2), "turned 180°"),
    "turned clockwise": (lambda f: np.rot90(f, -1), "turned 90° clockwise"),
    "turned counter-clockwise": (lambda f: np.rot90(f, 1), "turned 90° counter-clockwise"),
    "mirrored": (lambda f: f[:, ::-1], "mirrored left to right"),
    "mirrored, turned": (lambda f: np.rot90(f, 1)[:, ::-1], "mirrored across its other diagonal"),
    "flipped": (lambda f: f[::-1, :], "mirrored top to bottom"),
    "flipped, turned": (lambda f: np.rot90(f, 1)[::-1, :], "mirrored across its diagonal"),
}


def frames_of(maze: Maze, profile: str, cells: list[tuple[int, int]]) -> Iterator[np.ndarray]:
    """The frame as the twin starts (the robot on the start cell), then one with the robot
    on each of `cells`."""
    world = TwinWorld(maze, TwinConfig(seed=0, camera=load_camera_profile(profile)))
    try:
        yield world.camera_frame()
        for cell in cells:
            world.place_robot(cell, Direction.N)
            assert world.true_cell() == cell
            yield world.camera_frame()
    finally:
        world.close()


@pytest.mark.slow
@pytest.mark.parametrize("turn", list(TURNS))
@pytest.mark.parametrize(
    ("maze_name", "profile"), [("lab-15x15", "ideal"), ("lab-6x6-6", "webcam")]
)
def test_a_turned_or_mirrored_camera_still_finds_the_right_cells(
    maze_name: str, profile: str, turn: str, caplog: pytest.LogCaptureFixture
) -> None:
    maze = load_maze(maze_name)
    change, name = TURNS[turn]
    free = [c for c in np.ndindex(maze.rows, maze.cols) if maze.is_free(c)]
    cells = [free[k] for k in np.random.default_rng(4).choice(len(free), 5, replace=False)]
    first, *posed = (np.ascontiguousarray(change(f)) for f in frames_of(maze, profile, cells))
    locator = RobotLocator.for_maze(maze)
    with caplog.at_level(logging.INFO, logger="mazelab.vision.orientation"):
        locator.calibrate(first)
    assert locator.calibration.seen_as == name, f"{turn}: taken as {locator.calibration.seen_as}"
    if name != AS_MAPPED:
        assert f"the frame shows the maze {name} " in caplog.text, caplog.text
    found = [locator.locate(frame).cell for frame in posed]
    assert found == cells, f"{turn}: found {found}, the robot stood on {cells}"


QUARTER_TURNS = [t for t in TURNS if "turned" in t and t != "turned 180"]


@pytest.mark.slow
@pytest.mark.parametrize("profile", ["ideal", "webcam"])
def test_a_maze_that_is_not_square_turned_90_still_finds_the_right_cells(profile: str) -> None:
    # the frame shows 18 rows of 12 cells: a grid fitted as mapped is refused, the turned
    # one is fitted and the cubes tell which of the four quarter turns it is
    maze = load_maze("dyna-18x12")
    free = [c for c in np.ndindex(maze.rows, maze.cols) if maze.is_free(c)]
    cells = [free[k] for k in np.random.default_rng(5).choice(len(free), 4, replace=False)]
    frames = list(frames_of(maze, profile, cells))
    for turn in QUARTER_TURNS:
        change, name = TURNS[turn]
        first, *posed = (np.ascontiguousarray(change(f)) for f in frames)
        locator = RobotLocator.for_maze(maze)
        calibration = locator.calibrate(first)
        assert (calibration.rows, calibration.cols) == (12, 18), "the map's shape, not the frame's"
        assert calibration.seen_as == name, f"{profile}, {turn}: taken as {calibration.seen_as}"
        found = [locator.locate(frame).cell for frame in posed]
        assert found == cells, f"{profile}, {turn}: found {found}, the robot stood on {cells}"


def test_a_maze_that_is_not_square_turned_90_without_its_cubes_is_refused() -> None:
    maze = load_maze("dyna-18x12")
    turned = np.ascontiguousarray(np.rot90(next(frames_of(maze, "webcam", [])), 1))
    said = re.escape("turned 90° (18 rows of 12 cells)")
    with pytest.raises(WayUnknownError, match=said) as raised:
        calibrate(turned, maze.rows, maze.cols, maze.cell_size_m)  # no cubes given
    assert "\n" not in str(raised.value)


def test_the_wrong_maze_file_is_refused() -> None:
    maze = load_maze("lab-15x15")
    other = random_maze(15, 15, len(maze.obstacle_cells), np.random.default_rng(9))
    frame = next(frames_of(maze, "ideal", []))
    with pytest.raises(CalibrationError, match="is it this maze's file"):
        calibrate_for_maze(frame, other)


def test_without_cubes_the_grid_is_taken_as_mapped() -> None:
    # nothing to match: the frame is not even looked at
    empty = np.zeros((6, 6), bool)
    way, (a, t) = orientation(np.zeros((1, 1), np.uint8), None, empty)  # type: ignore[arg-type]
    assert way == AS_MAPPED and (a == np.eye(2)).all() and not t.any()  # noqa: PT018


@pytest.mark.parametrize(
    ("rows", "cols", "fitted", "ways"),
    [(6, 6, (6, 6), 8), (12, 18, (12, 18), 4), (12, 18, (18, 12), 4)],
)
def test_every_way_maps_the_grid_onto_itself(
    rows: int, cols: int, fitted: tuple[int, int], ways: int
) -> None:
    found = symmetries(rows, cols, fitted)
    assert len(found) == ways, list(found)
    fitted_rows, fitted_cols = fitted
    centres = np.array([[c + 0.5, r + 0.5] for r in range(fitted_rows) for c in range(fitted_cols)])
    for name, (a, t) in found.items():
        mapped = centres @ a.T + t
        cells = {(int(y), int(x)) for x, y in np.floor(mapped)}
        assert cells == {(r, c) for r in range(rows) for c in range(cols)}, name
    assert blocked_cells(load_maze("lab-6x6-6")).sum() == 6
    with pytest.raises(ValueError, match="cannot show"):
        symmetries(12, 18, (12, 12))


def test_vision_check_says_which_way_the_frame_shows_the_maze(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from mazelab.cli.main import main

    maze = load_maze("lab-15x15")
    image = tmp_path / "upside-down.png"
    cv2.imwrite(str(image), np.rot90(next(frames_of(maze, "ideal", [])), 2))
    argv = ["vision", "check", "--backend", "real", "--maze", "lab-15x15", "--camera",
            str(image), "--out", str(tmp_path / "check")]  # fmt: skip
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "; the frame shows the maze turned 180°" in out, out
    assert "disc  detector: cell (14, 0)" in out, out  # the robot on the start cell


@pytest.mark.slow
def test_a_run_through_a_camera_mounted_turned_and_mirrored_learns_as_the_ideal_one(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # the twin's camera rolled 90° about its axis (rendered so) and its driver mirroring:
    # the loop's vision finds the way from the cubes and corrects nothing it need not
    from mazelab.cli.main import main

    profile = tmp_path / "turned.yaml"
    profile.write_text("roll_deg: 90\nmirrored: true\n", "utf-8")
    config = RunConfig(maze="lab-6x6-6", learner="env-dyna", trials=3, seed=0)
    _, ideal = start_run(config, tmp_path / "ideal")
    argv = ["run", "--maze", "lab-6x6-6", "--learner", "env-dyna", "--trials", "3",
            "--camera-profile", str(profile), "--out", str(tmp_path / "turned")]  # fmt: skip
    assert main(argv) == 0
    out = capsys.readouterr().out
    turned = json.loads((tmp_path / "turned" / "summary.json").read_text("utf-8"))
    assert turned["actions_per_trial"] == ideal["actions_per_trial"], (
        f"turned {turned['actions_per_trial']}, ideal {ideal['actions_per_trial']}"
    )
    assert (turned["corrections"], turned["interventions"]) == (0, 0), turned
    way = "mirrored across its other diagonal"
    assert turned["camera"]["seen_as"] == way, turned["camera"]
    assert ideal["camera"]["seen_as"] == AS_MAPPED, ideal["camera"]
    for summary in (turned, ideal):  # the free inner lines of the turned grid show tape too
        assert summary["camera"]["lines_on_tape"] >= MIN_ON_TAPE, summary["camera"]
        assert 0 <= summary["camera"]["inner_fit_gap_cells"] <= 0.05, summary["camera"]
    assert f"camera: the frame shows the maze {way} (told by its cubes" in out, out
