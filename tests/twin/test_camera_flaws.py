"""The twin's camera with a lab camera's flaws: the ideal profile is the old camera pixel for
pixel, the pose is rendered (the tape lands where the tilted camera's projection puts it),
the flaws are seeded, and the vision holds under them — right cells, never a wrong trusted
one, and a refusal in one line when part of the maze is out of view."""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest

from mazelab.directions import Direction
from mazelab.maze.io import load_maze
from mazelab.maze.model import INCH_M, Maze
from mazelab.vision.calibrate import calibrate, calibrate_for_maze
from mazelab.vision.camera_profile import CameraProfile, load_camera_profile
from mazelab.vision.detect_disc import detect_disc
from mazelab.vision.grid_view import CalibrationError
from mazelab.vision.locator import RobotLocator
from mazelab.vision.types import DISC_AHEAD_M
from tests.conftest import REPO_ROOT
from twin.world import TwinConfig, TwinWorld

MAZE = load_maze("lab-15x15")
SENSOR = CameraProfile(supersample=2)
TILTED = dataclasses.replace(
    SENSOR, tilt_deg=10, tilt_toward_deg=120, field_margin=0.15
).aimed_at_centre()


def _frames(profile: CameraProfile, seed: int, count: int = 3) -> list[np.ndarray]:
    world = TwinWorld(load_maze("lab-6x6-6"), TwinConfig(seed=seed, camera=profile))
    try:
        return [world.camera_frame() for _ in range(count)]
    finally:
        world.close()


def test_the_ideal_profile_is_the_default_camera_pixel_for_pixel() -> None:
    default = _frames(CameraProfile(), 4)
    ideal = _frames(load_camera_profile("ideal"), 4)
    assert all(np.array_equal(a, b) for a, b in zip(default, ideal, strict=True))


def test_flaws_are_seeded() -> None:
    webcam = load_camera_profile("webcam")
    first, again, other = _frames(webcam, 1), _frames(webcam, 1), _frames(webcam, 2)
    assert all(np.array_equal(a, b) for a, b in zip(first, again, strict=True)), "same seed"
    assert not np.array_equal(first[1], other[1]), "another seed gave the same flicker and noise"


def test_a_mirroring_driver_flips_the_frame_and_its_projection() -> None:
    noisy = CameraProfile(flicker=0.1, noise_counts=4.0)
    plain = _frames(noisy, 3)
    mirrored = _frames(dataclasses.replace(noisy, mirrored=True), 3)
    for a, b in zip(plain, mirrored, strict=True):
        assert np.array_equal(b, a[:, ::-1]), "the mirrored frame is not the plain one flipped"
    world = TwinWorld(MAZE, TwinConfig(seed=0, camera=CameraProfile(mirrored=True)))
    try:
        calibration = calibrate(world.camera_frame(), MAZE.rows, MAZE.cols, MAZE.cell_size_m)
        x, y = MAZE.cell_centre_m((0, 0))  # the north-west cell: at the frame's top right
        ((u, v),) = world.camera.project_to_frame(np.array([[x, y, 0.0]]))
    finally:
        world.close()
    # calibrated without the cubes, as mapped: its cell (0, 0) is the frame's top left, so
    # the true north-west cell lies where its cell (0, 14) is drawn
    pu, pv = calibration.to_image(14.5, 0.5)
    assert math.hypot(pu - u, pv - v) < 1.0, (
        f"projected at ({u:.1f}, {v:.1f}), seen ({pu:.1f}, {pv:.1f})"
    )


def test_tilt_is_rendered_by_the_cameras_pose() -> None:
    world = TwinWorld(MAZE, TwinConfig(seed=0, camera=TILTED))
    try:
        frame = world.camera_frame()
        calibration = calibrate_for_maze(frame, MAZE)
        worst = 0.0
        for r in (0, 7, 14):
            for c in (0, 7, 14):
                x, y = MAZE.cell_centre_m((r, c))
                ((u, v),) = world.camera.project_to_frame(np.array([[x, y, 0.0]]))
                pu, pv = calibration.to_image(c + 0.5, r + 0.5)
                worst = max(worst, math.hypot(pu - u, pv - v))
        eye_x, eye_y, _ = world.camera.eye_m
        nadir = calibration.nadir()
    finally:
        world.close()
    assert worst < 1.0, f"a cell centre is {worst:.2f} px from the tilted camera's projection"
    true_nadir = ((eye_x + MAZE.width_m / 2) / MAZE.cell_size_m,
                  (MAZE.height_m / 2 - eye_y) / MAZE.cell_size_m)  # fmt: skip
    assert math.dist(nadir, true_nadir) < 0.1, f"nadir {nadir}, camera above {true_nadir}"


CONDITIONS = {
    "blur 2 px": dataclasses.replace(SENSOR, blur_px=2.0),
    "light 40% + vignetting 30%": dataclasses.replace(SENSOR, gradient=0.4, vignetting=0.3),
    "tilt 10 deg": TILTED,
    "k1 -0.25": dataclasses.replace(SENSOR, k1=-0.25),
    "JPEG 30": dataclasses.replace(SENSOR, jpeg_quality=30),
    "320x240": dataclasses.replace(SENSOR, width_px=320, height_px=240),
    "webcam": load_camera_profile("webcam"),
}


@pytest.mark.slow
@pytest.mark.parametrize("name", CONDITIONS)
def test_the_runs_vision_finds_the_right_cell_and_never_trusts_a_wrong_one(name: str) -> None:
    world = TwinWorld(MAZE, TwinConfig(seed=3, camera=CONDITIONS[name]))
    rng = np.random.default_rng(11)
    free = [c for c in np.ndindex(MAZE.rows, MAZE.cols) if MAZE.is_free(c)]
    right = wrong = missed = 0
    try:
        locator = RobotLocator.for_maze(MAZE)
        locator.calibrate(world.camera_frame())
        for _ in range(40):
            cell = free[int(rng.integers(len(free)))]
            offset = rng.uniform(-2.0, 2.0, 2) * INCH_M  # a move ends near the centre
            world.place_robot(cell, Direction(int(rng.integers(4))), offset_m=tuple(offset))
            found = locator.locate(world.camera_frame())
            truth = world.true_cell()
            if not found.found:
                missed += 1
            elif found.cell == truth:
                right += 1
            else:
                wrong += 1
    finally:
        world.close()
    assert wrong == 0, f"{name}: {wrong} wrong cells reported as trusted"
    assert right >= 39, f"{name}: {right} right of 40 ({missed} not found)"


def _refusal(maze: Maze, profile: CameraProfile, seed: int) -> str:
    """The one-line message calibration refuses the twin's frame with."""
    world = TwinWorld(maze, TwinConfig(seed=seed, camera=profile))
    try:
        frame = world.camera_frame()
    finally:
        world.close()
    with pytest.raises(CalibrationError) as error:
        calibrate_for_maze(frame, maze)
    message = str(error.value)
    assert "\n" not in message, message
    return message


# a webcam's flaws, which fade the tape where the frame cuts it: out of view, not a bad fit
FADING = dataclasses.replace(
    SENSOR, blur_px=1.5, gradient=0.2, vignetting=0.15, k1=-0.1, noise_counts=3, jpeg_quality=80
)


@pytest.mark.parametrize(
    ("profile", "edge"),
    [
        (dataclasses.replace(SENSOR, offset_north_m=-0.4), "north"),
        (dataclasses.replace(SENSOR, tilt_deg=6, tilt_toward_deg=0), "south"),
        (dataclasses.replace(FADING, offset_east_m=0.4), "west"),
        (dataclasses.replace(FADING, width_px=320, height_px=240, offset_north_m=-0.4), "north"),
        (
            dataclasses.replace(
                FADING, width_px=1280, height_px=720, tilt_deg=3, tilt_toward_deg=200
            ),
            "north",
        ),
    ],
    ids=[
        "moved south",
        "tilted north",
        "moved east, fading",
        "320x240 moved south, fading",
        "1280x720 tilted 3 deg, fading",
    ],
)
def test_a_maze_partly_out_of_view_is_refused_in_one_line(
    profile: CameraProfile, edge: str
) -> None:
    message = _refusal(MAZE, profile, 0)
    assert f"{edge} edge" in message and "not in view" in message, message  # noqa: PT018


@pytest.mark.parametrize("seed", range(4))
def test_a_frame_showing_a_fifth_of_the_maze_names_the_edge_out_of_view(seed: int) -> None:
    """lab-6x6-6 seen by a camera 1.5 m south: one row and a half of the maze at the top of
    the frame. Whatever grid is fitted to that, the refusal names the north edge: until
    0.27.0 one seed in four fitted a grid of 1,394 px a cell, every side of the frame then
    counted as reached by tape, and the message blamed the east edge."""
    message = _refusal(load_maze("lab-6x6-6"), CameraProfile(offset_north_m=-1.5), seed)
    assert "north edge" in message and "east" not in message, message  # noqa: PT018


def test_something_bright_beyond_the_maze_does_not_stretch_the_grid() -> None:
    # tilted east and not re-aimed, the camera sees the plywood's lit east edge: a long bright
    # bar beyond the maze that the tape's outline took in (refused until 0.12.0: "the fitted
    # grid's east edge lies on flat floor")
    profile = dataclasses.replace(
        FADING, width_px=320, height_px=240, tilt_deg=6, tilt_toward_deg=90
    )
    world = TwinWorld(MAZE, TwinConfig(seed=0, camera=profile))
    try:
        locator = RobotLocator.for_maze(MAZE)
        locator.calibrate([world.camera_frame()])
        seen = []
        for cell in [(14, 0), (0, 14), (7, 7), (0, 0), (14, 14)]:
            if MAZE.is_free(cell):
                world.place_robot(cell, Direction.N)
                found = locator.locate(world.camera_frame(), heading_rad=Direction.N.yaw_rad)
                seen.append((world.true_cell(), found.cell if found.found else None))
    finally:
        world.close()
    assert all(truth == cell for truth, cell in seen), f"(true, found) cells: {seen}"


def test_a_frame_with_no_maze_is_refused() -> None:
    with pytest.raises(CalibrationError, match="no tape grid"):
        calibrate_for_maze(np.full((480, 512), 60, np.uint8), MAZE)


def test_vision_check_reads_an_image_file(tmp_path: Path) -> None:
    frame = _frames(load_camera_profile("webcam"), 0, 1)[0]
    image = tmp_path / "lab.png"
    cv2.imwrite(str(image), frame)
    done = subprocess.run(
        [sys.executable, "-m", "mazelab", "vision", "check", "--backend", "real", "--maze",
         "lab-6x6-6", "--camera", str(image), "--out", str(tmp_path / "out")],
        cwd=REPO_ROOT, capture_output=True, text=True, timeout=120, check=False,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "disc  detector: cell (5, 0)" in done.stdout, done.stdout
    assert (tmp_path / "out" / "vision-check.png").is_file()


def test_tracking_does_not_take_a_border_corner_for_the_disc() -> None:
    # the robot lifted from the start cell to the far side: the tracking window round its
    # last place holds only the border's corner, bright and compact; it must fall back to the
    # whole grid rather than report the corner's cell
    maze = load_maze("lab-6x6-6")
    world = TwinWorld(maze, TwinConfig(seed=0, camera=load_camera_profile("webcam")))
    try:
        locator = RobotLocator.for_maze(maze)
        first = world.camera_frame()
        locator.calibrate(first)
        assert locator.locate(first).cell == (5, 0)
        world.place_robot((3, 4), Direction.N)
        found = locator.locate(world.camera_frame())
    finally:
        world.close()
    assert found.cell == (3, 4), f"after the lift the locator said {found}"


@pytest.mark.slow
@pytest.mark.parametrize("profile", ["ideal", "webcam"])
def test_a_tracking_window_left_without_the_robot_never_gives_a_wrong_cell(profile: str) -> None:
    # the robot lifted anywhere between looks: the window round its last place holds cube
    # edges, tape and border pieces cut by the window's edge; none may pass for the disc
    # (one did, at the window's edge, before pieces were outlined in the whole frame)
    world = TwinWorld(MAZE, TwinConfig(seed=1, camera=load_camera_profile(profile)))
    rng = np.random.default_rng(5)
    free = [c for c in np.ndindex(MAZE.rows, MAZE.cols) if MAZE.is_free(c)]
    wrong = []
    try:
        locator = RobotLocator.for_maze(MAZE)
        locator.calibrate(world.camera_frame())
        for _ in range(120):
            cell = free[int(rng.integers(len(free)))]
            offset = rng.uniform(-2.0, 2.0, 2) * INCH_M
            world.place_robot(cell, Direction(int(rng.integers(4))), offset_m=tuple(offset))
            found = locator.locate(world.camera_frame())
            if found.found and found.cell != world.true_cell():
                wrong.append((found.cell, world.true_cell(), round(found.confidence, 2)))
    finally:
        world.close()
    assert not wrong, f"{profile}: trusted wrong cells (said, true, confidence): {wrong}"


@pytest.mark.slow
def test_the_disc_leans_back_by_the_amount_the_detector_takes_off() -> None:
    world = TwinWorld(MAZE, TwinConfig(seed=2, camera=SENSOR))
    ahead_m, left_m = [], []
    try:
        calibration = calibrate_for_maze(world.camera_frame(), MAZE)
        for cell in [(1, 1), (7, 7), (13, 3), (3, 12)]:
            for heading in Direction:
                world.place_robot(cell, heading)
                for _ in range(60):  # at rest on its rear caster
                    world.step()
                x_m, y_m, yaw = world.true_pose()
                found = detect_disc(world.camera_frame(), calibration)
                fx, fy = calibration.disc_floor_point(found.u, found.v)  # cells, y south
                east_m = fx * MAZE.cell_size_m - (x_m + MAZE.width_m / 2)
                north_m = (MAZE.height_m / 2 - y_m) - fy * MAZE.cell_size_m
                ahead_m.append(east_m * math.cos(yaw) + north_m * math.sin(yaw))
                left_m.append(-east_m * math.sin(yaw) + north_m * math.cos(yaw))
    finally:
        world.close()
    assert abs(float(np.mean(ahead_m)) - DISC_AHEAD_M) < 0.0004, (
        f"the disc stands {1e3 * np.mean(ahead_m):+.2f} mm ahead of the axle at rest; "
        f"DISC_AHEAD_M says {1e3 * DISC_AHEAD_M:+.2f} mm"
    )
    assert abs(float(np.mean(left_m))) < 0.0004, f"sideways {1e3 * np.mean(left_m):+.2f} mm"


@pytest.mark.slow
def test_with_the_heading_a_robot_near_a_cell_border_is_found_and_never_wrong() -> None:
    world = TwinWorld(MAZE, TwinConfig(seed=4, camera=SENSOR))
    rng = np.random.default_rng(5)
    free = [c for c in np.ndindex(MAZE.rows, MAZE.cols) if MAZE.is_free(c)]
    headed = {"right": 0, "wrong": 0}
    unheaded = {"right": 0, "wrong": 0}
    poses = 0
    try:
        locator = RobotLocator.for_maze(MAZE)
        locator.calibrate(world.camera_frame())
        while poses < 30:
            cell = free[int(rng.integers(len(free)))]
            heading = Direction(int(rng.integers(4)))
            offset = rng.choice([-1.0, 1.0], 2) * rng.uniform(0.40, 0.49, 2) * MAZE.cell_size_m
            world.place_robot(cell, heading, offset_m=(float(offset[0]), float(offset[1])))
            for _ in range(60):  # at rest
                world.step()
            x_m, y_m, _ = world.true_pose()
            fx = (x_m + MAZE.width_m / 2) / MAZE.cell_size_m
            fy = (MAZE.height_m / 2 - y_m) / MAZE.cell_size_m
            if not 0.022 <= min(abs(fx - round(fx)), abs(fy - round(fy))) <= 0.04:
                continue  # the axle 3.4-6 mm from a border: the lean (2.2 mm) matters
            poses += 1
            frame, truth = world.camera_frame(), world.true_cell()
            for tally, heading_rad in ((headed, heading.yaw_rad), (unheaded, None)):
                locator.tracker.forget()
                found = locator.locate(frame, heading_rad=heading_rad)
                if found.found:
                    tally["right" if found.cell == truth else "wrong"] += 1
    finally:
        world.close()
    assert headed["wrong"] == unheaded["wrong"] == 0, f"wrong cells trusted: {headed}, {unheaded}"
    assert headed["right"] >= 28, f"with the heading {headed['right']} of 30 near a border found"
    assert headed["right"] > unheaded["right"], f"no gain from the heading: {headed}, {unheaded}"


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 2])
def test_the_poor_camera_calibrates_and_never_gives_a_wrong_cell(seed: int) -> None:
    # 320x240, tilted 8 deg, soft, barrel distortion, noisy: its specks once pulled the
    # tape's outline off the grid, and a lens that took off a third of the bending was not
    # kept; now it calibrates with the lens and the detector either is right or says so
    world = TwinWorld(MAZE, TwinConfig(seed=seed, camera=load_camera_profile("poor")))
    rng = np.random.default_rng(seed)
    free = [c for c in np.ndindex(MAZE.rows, MAZE.cols) if MAZE.is_free(c)]
    right = wrong = 0
    try:
        locator = RobotLocator.for_maze(MAZE)
        calibration = locator.calibrate(world.camera_frame())
        assert calibration.lens.k1 < -0.05, f"the barrel lens was not found: {calibration.lens}"
        for _ in range(40):
            cell = free[int(rng.integers(len(free)))]
            offset = rng.uniform(-2.0, 2.0, 2) * INCH_M
            world.place_robot(cell, Direction(int(rng.integers(4))), offset_m=tuple(offset))
            found = locator.locate(world.camera_frame())
            if found.found:
                right += found.cell == world.true_cell()
                wrong += found.cell != world.true_cell()
    finally:
        world.close()
    assert wrong == 0, f"poor camera, seed {seed}: {wrong} wrong cells trusted"
    assert right >= 36, f"poor camera, seed {seed}: only {right} of 40 found"


def test_bright_specks_off_the_grid_do_not_move_the_calibration() -> None:
    world = TwinWorld(load_maze("lab-6x6-6"), TwinConfig(seed=0))
    try:
        frame = world.camera_frame()
    finally:
        world.close()
    clean = calibrate_for_maze(frame, load_maze("lab-6x6-6"))
    speckled = frame.copy()
    for x, y in [(12, 12), (490, 20), (20, 460), (480, 450), (250, 8)]:
        speckled[y : y + 6, x : x + 6] = 255  # noise specks on the floor, past the border
    noisy = calibrate_for_maze(speckled, load_maze("lab-6x6-6"))
    corners = np.array([[0.0, 0.0], [6.0, 0.0], [6.0, 6.0], [0.0, 6.0]])
    moved = max(math.dist(clean.to_image(*c), noisy.to_image(*c)) for c in corners)
    assert moved < 0.5, f"specks moved a grid corner by {moved:.2f} px"
