"""Frames of another size than the calibration's: refused in one line, never located on a
grid fitted to other pixels (a camera whose resolution changed would report wrong cells)."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from mazelab.errors import DeviceError
from mazelab.interface.backends import open_backend
from mazelab.interface.correction import Corrector
from mazelab.interface.sight import Sight
from mazelab.interface.state import LoopState
from mazelab.link.client import RobotClient
from mazelab.maze.io import load_maze
from mazelab.runs.config import RunConfig
from mazelab.vision.camera import Camera
from mazelab.vision.locator import RobotLocator, calibrated_detector
from twin.world import TwinConfig, TwinWorld

MAZE = load_maze("lab-6x6-6")


@pytest.fixture(scope="module")
def frame() -> np.ndarray:
    world = TwinWorld(MAZE, TwinConfig(seed=0))
    try:
        return world.camera_frame()
    finally:
        world.close()


def test_calibrating_on_frames_of_two_sizes_is_refused(frame: np.ndarray) -> None:
    smaller = cv2.resize(frame, (320, 240), interpolation=cv2.INTER_AREA)
    with pytest.raises(ValueError, match=r"frames of different sizes, 320x240, 512x480"):
        RobotLocator.for_maze(MAZE).calibrate([frame, smaller])


def test_locating_in_a_frame_of_another_size_is_refused(frame: np.ndarray) -> None:
    locator = RobotLocator.for_maze(MAZE)
    locator.calibrate(frame)
    assert locator.locate(frame).cell == (5, 0)
    smaller = cv2.resize(frame, (320, 240), interpolation=cv2.INTER_AREA)
    with pytest.raises(ValueError, match=r"a 320x240 frame, calibrated on 512x480 ones"):
        locator.locate(smaller)


class ResolutionDrop:
    """A camera whose driver drops to 320x240 after its first frame (the twin's frames,
    resized as a webcam's own scaler would)."""

    def __init__(self, inner: Camera) -> None:
        self.inner = inner
        self.frames = 0

    def grab(self) -> np.ndarray:
        """The inner camera's frame, at 320x240 after the first."""
        frame = self.inner.grab()
        self.frames += 1
        if self.frames == 1:
            return frame
        return np.asarray(cv2.resize(frame, (320, 240), interpolation=cv2.INTER_AREA))

    def close(self) -> None:
        """Close the inner camera."""
        self.inner.close()


def test_the_loop_stops_in_one_line_when_the_cameras_resolution_changes() -> None:
    backend = open_backend(RunConfig(maze="lab-6x6-6"), MAZE)
    try:
        camera = ResolutionDrop(backend.camera)
        calibration, detector = calibrated_detector("disc", camera.grab(), MAZE)
        corrector = Corrector(
            RobotClient(backend.link), Sight(camera, calibration, detector),
            LoopState(cell=MAZE.start, known_free={MAZE.start}),
        )  # fmt: skip
        with pytest.raises(DeviceError) as raised:
            corrector.look()
    finally:
        backend.close()
    text = str(raised.value)
    assert "a 320x240 frame, the run calibrated on 512x480 ones" in text, text
    assert "\n" not in text
