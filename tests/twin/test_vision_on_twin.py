"""Vision on the twin's rendered frames: calibration against the camera's own projection,
both detectors against the true pose, robustness, camera sources and recording."""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator
from pathlib import Path

import cv2
import numpy as np
import pytest

from hardware.camera import OpenCVCamera
from mazelab.directions import Direction
from mazelab.errors import DeviceError
from mazelab.maze.io import load_maze
from mazelab.maze.model import INCH_M, Maze
from mazelab.vision.calibrate import calibrate_for_maze
from mazelab.vision.camera import RecordingCamera
from mazelab.vision.detect_blob import detect_blob
from mazelab.vision.detect_disc import detect_disc
from mazelab.vision.detect_paper import detect_paper
from mazelab.vision.grid_view import CalibrationError
from mazelab.vision.track import TrackingDetector
from mazelab.vision.types import Calibration, Detection
from twin.camera_source import TwinCamera
from twin.world import TwinConfig, TwinWorld

Detector = Callable[[np.ndarray, Calibration], Detection]
DETECTORS: dict[str, Detector] = {
    "paper": detect_paper,
    "blob": detect_blob,
    "tracking": TrackingDetector(),  # window round the last pose, whole grid when it misses
}


@pytest.fixture(scope="module")
def world() -> Iterator[TwinWorld]:
    w = TwinWorld(load_maze("lab-15x15"), TwinConfig(seed=11))
    yield w
    w.close()


@pytest.fixture(scope="module")
def calibration(world: TwinWorld) -> Calibration:
    return calibrate_for_maze(world.camera_frame(), world.maze)


TINY_MAZE = """\
name: tiny-4x4
cell_size_in: 6
map: |
  ...G
  .#..
  ..#.
  S...
"""


def _worst_centre_error_px(maze: Maze) -> float:
    """Calibrate from a twin frame; the largest cell-centre error against the true projection."""
    w = TwinWorld(maze, TwinConfig(seed=1))
    try:
        cal = calibrate_for_maze(w.camera_frame(), maze)
        worst = 0.0
        for r in range(maze.rows):
            for c in range(maze.cols):
                x, y = maze.cell_centre_m((r, c))
                ((u, v),) = w.camera.project(np.array([[x, y, 0.0]]))
                pu, pv = cal.to_image(c + 0.5, r + 0.5)
                worst = max(worst, float(np.hypot(pu - u, pv - v)))
        return worst
    finally:
        w.close()


@pytest.mark.parametrize("name", ["lab-15x15", "lab-6x6-6", "lab-6x6-12", "dyna-18x12"])
def test_calibration_recovers_cell_centres_within_one_pixel(name: str) -> None:
    worst = _worst_centre_error_px(load_maze(name))
    assert worst < 1.0, f"{name}: a cell centre is {worst:.2f} px from the true projection"


def test_a_small_maze_calibrates_from_its_inner_crossings(tmp_path: Path) -> None:
    # a 4x4 maze shows only its 9 inner crossings: the borders stand on its outer tape
    path = tmp_path / "tiny.yaml"
    path.write_text(TINY_MAZE)
    worst = _worst_centre_error_px(load_maze(path))
    assert worst < 1.0, f"4x4: a cell centre is {worst:.2f} px from the true projection"


def test_calibration_needs_a_grid() -> None:
    with pytest.raises(CalibrationError, match="no tape grid"):
        calibrate_for_maze(np.zeros((480, 512), np.uint8), load_maze("lab-6x6-6"))


def _random_pose(world: TwinWorld, rng: np.random.Generator) -> float:
    """Place the robot anywhere free; returns its distance to the nearest cell border [m]."""
    free = [c for c in np.ndindex(world.maze.rows, world.maze.cols) if world.maze.is_free(c)]
    cell = free[int(rng.integers(len(free)))]
    offset = rng.uniform(-2.9, 2.9, 2) * INCH_M
    world.place_robot(cell, Direction(int(rng.integers(4))), offset_m=(offset[0], offset[1]),
                      yaw_error_rad=float(rng.uniform(-0.4, 0.4)))  # fmt: skip
    x, y, _ = world.true_pose()
    cx, cy = world.maze.cell_centre_m(world.true_cell() or cell)
    return world.maze.cell_size_m / 2 - max(abs(x - cx), abs(y - cy))


@pytest.mark.slow
def test_both_detectors_give_the_true_cell_on_500_random_poses(
    world: TwinWorld, calibration: Calibration
) -> None:
    rng = np.random.default_rng(5)
    far = {name: [0, 0] for name in DETECTORS}
    near = {name: [0, 0] for name in DETECTORS}
    while min(far["paper"][0], 500) < 500:
        margin = _random_pose(world, rng)
        truth = world.true_cell()
        frame = world.camera_frame()
        for name, detect in DETECTORS.items():
            tally = far if margin >= INCH_M else near
            tally[name][0] += 1
            tally[name][1] += detect(frame, calibration).cell == truth
    for name in DETECTORS:
        assert far[name][1] == far[name][0], (
            f"{name}: {far[name][0] - far[name][1]} wrong of {far[name][0]}"
        )
        rate = near[name][1] / near[name][0]
        assert rate >= 0.9, f"{name}: within 1 inch of a border only {rate:.1%} right"


@pytest.mark.parametrize("name", DETECTORS)
def test_no_robot_means_not_found(world: TwinWorld, calibration: Calibration, name: str) -> None:
    empty = world.camera.add_noise(world.camera.clean_frame(None))
    detection = DETECTORS[name](empty, calibration)
    assert not detection.found
    assert detection.cell is None


@pytest.mark.parametrize("name", DETECTORS)
@pytest.mark.parametrize(
    ("gain", "offset", "sigma"),
    [(1.0, 0, 8.0), (0.6, 0, 2.0), (0.7, 40, 2.0), (1.0, -30, 0.0), (1.3, 10, 4.0)],
)
def test_noise_brightness_and_contrast(
    world: TwinWorld, calibration: Calibration, name: str, gain: float, offset: int, sigma: float
) -> None:
    rng = np.random.default_rng(3)
    for cell in [(7, 7), (14, 0), (0, 14), (9, 3)]:
        world.place_robot(cell, Direction.N, offset_m=(0.5 * INCH_M, -0.5 * INCH_M))
        frame = (
            world.camera_frame().astype(np.float64) * gain
            + offset
            + rng.normal(0, sigma, (480, 512))
        )
        changed = np.clip(frame, 0, 255).astype(np.uint8)
        detection = DETECTORS[name](changed, calibration)
        assert detection.cell == cell, (
            f"{name} at gain {gain}, offset {offset}, noise {sigma}: {detection}"
        )


def test_half_occluded_disc(world: TwinWorld, calibration: Calibration) -> None:
    world.place_robot((7, 7), Direction.N)
    frame = world.camera_frame()
    x, y, _ = world.true_pose()
    ((u, _v),) = world.camera.project(np.array([[x, y, world.params.height_m]]))
    frame[:, : round(u)] = np.minimum(frame[:, : round(u)], 20)  # something dark over the west half
    blob = detect_blob(frame, calibration)
    assert blob.found
    assert blob.cell == (7, 7)
    assert blob.confidence < 0.8, f"half a disc should not look certain: {blob.confidence:.2f}"


def test_video_round_trip_gives_the_same_cells(
    tmp_path: Path, world: TwinWorld, calibration: Calibration
) -> None:
    path = tmp_path / "run.mp4"
    recorder = RecordingCamera(TwinCamera(world), path, fps=5)
    cells = []
    for cell in [(14, 0), (13, 0), (12, 1), (7, 7), (0, 14)]:
        world.place_robot(cell, Direction.N)
        detect_blob(recorder.grab(), calibration)
        cells.append(cell)
    recorder.close()
    camera = OpenCVCamera(str(path))
    try:
        seen = [detect_blob(camera.grab(), calibration).cell for _ in cells]
    finally:
        camera.close()
    assert seen == cells
    camera = OpenCVCamera(str(path))
    try:
        for _ in cells:
            camera.grab()
        with pytest.raises(DeviceError, match="no frame could be read"):
            camera.grab()
    finally:
        camera.close()


def test_camera_that_does_not_open_is_one_line() -> None:
    with pytest.raises(
        DeviceError, match=r"field '--camera': video source '/no/such.mp4' does not open"
    ):
        OpenCVCamera("/no/such.mp4")
    with pytest.raises(DeviceError, match=r"camera 57 does not open"):
        OpenCVCamera(57)


def test_vision_check_writes_an_annotated_png(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from mazelab.cli.main import main

    assert main(["vision", "check", "--maze", "lab-6x6-12", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "paper detector: cell (5, 0)" in out
    assert "blob  detector: cell (5, 0)" in out
    assert re.search(r"the inner crossings' own fit within 0\.0\d\d cells", out), out
    image = cv2.imread(str(tmp_path / "vision-check.png"))
    assert image is not None
    assert image.shape[1] == 512, f"the picture is {image.shape[1]} px wide, the frame 512"
    assert image.shape[0] > 480, "no caption strips round the 480-row frame"


def test_vision_check_of_a_frame_without_the_robot_keeps_the_picture_and_says_so(
    world: TwinWorld, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from mazelab.cli.main import main

    empty = tmp_path / "empty-maze.png"  # the maze as the camera sees it, the robot away
    cv2.imwrite(str(empty), world.camera.add_noise(world.camera.clean_frame(None)))
    out = tmp_path / "check"
    argv = ["vision", "check", "--maze", "lab-15x15", "--backend", "real", "--camera",
            str(empty), "--out", str(out)]  # fmt: skip
    assert main(argv) == 2
    err = capsys.readouterr().err
    picture = out / "vision-check.png"
    assert err == (
        f"mazelab: error: field '--camera': no detector found the robot in the frame "
        f"(what it saw: {picture})\n"
    ), err
    assert cv2.imread(str(picture)) is not None, "the picture of what was seen is kept"


def test_vision_check_never_writes_over_an_earlier_check(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from mazelab.cli.main import main

    earlier = tmp_path / "vision-check.png"
    earlier.write_bytes(b"an earlier check")
    assert main(["vision", "check", "--maze", "lab-6x6-12", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    assert "--out" in err, err
    assert "not empty" in err, err
    assert earlier.read_bytes() == b"an earlier check", "the earlier file was written over"


def test_tracking_searches_the_whole_grid_only_when_the_window_misses(
    world: TwinWorld, calibration: Calibration
) -> None:
    tracker = TrackingDetector()
    path = [(r, 0) for r in range(14, 9, -1) if world.maze.is_free((r, 0))]
    for cell in path:
        world.place_robot(cell)
        found = tracker(world.camera_frame(), calibration)
        assert found.cell == cell == detect_blob(world.camera_frame(), calibration).cell, cell
    assert tracker.full_searches == 1, "every look after the first should hit the window"
    world.place_robot((0, 14) if world.maze.is_free((0, 14)) else world.maze.goals[0])
    assert tracker(world.camera_frame(), calibration).found
    assert tracker.full_searches == 2, "a jump across the maze falls back to the whole grid"


def test_a_second_recording_never_writes_over_the_first(tmp_path: Path, world: TwinWorld) -> None:
    path = tmp_path / "run.mp4"
    paths = []
    for frames in (3, 2):
        recorder = RecordingCamera(TwinCamera(world), path, fps=5)
        for _ in range(frames):
            recorder.grab()
        recorder.close()
        paths.append(recorder.path)
    assert paths == [path, tmp_path / "run-2.mp4"], f"recorded to {paths}"
    for video, frames in ((path, 3), (tmp_path / "run-2.mp4", 2)):
        capture = cv2.VideoCapture(str(video))
        count = int(capture.get(cv2.CAP_PROP_FRAME_COUNT))
        capture.release()
        assert count == frames, f"{video.name} holds {count} frames, expected {frames}"


def test_the_disc_detector_leaves_opencvs_thread_count_as_it_found_it(
    world: TwinWorld, calibration: Calibration
) -> None:
    before = cv2.getNumThreads()
    cv2.setNumThreads(2)
    try:
        world.place_robot((7, 7), Direction.N)
        found = detect_disc(world.camera_frame(), calibration)
        assert found.cell == world.true_cell(), f"found {found}"
        assert cv2.getNumThreads() == 2, f"OpenCV left on {cv2.getNumThreads()} threads"
    finally:
        cv2.setNumThreads(before)
