"""A camera or image that cannot be used is refused in one line, with nothing of OpenCV's
own log before it (OpenCV writes that to the process's stderr, hence `capfd`)."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from hardware.camera import ImageFileCamera, OpenCVCamera
from mazelab.errors import DeviceError
from mazelab.vision.camera import RecordingCamera


def test_a_missing_image_is_said_not_to_exist(capfd: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(DeviceError, match=r"image '/no/such\.png' does not exist \(allowed: "):
        ImageFileCamera("/no/such.png")
    assert capfd.readouterr().err == "", "OpenCV wrote to stderr before the one-line error"


def test_a_file_that_is_not_an_image_is_said_so(
    tmp_path: Path, capfd: pytest.CaptureFixture[str]
) -> None:
    fake = tmp_path / "frame.png"
    fake.write_text("not a picture")
    with pytest.raises(DeviceError, match=r"frame\.png' cannot be read as an image"):
        ImageFileCamera(str(fake))
    assert capfd.readouterr().err == "", "OpenCV wrote to stderr before the one-line error"


def test_a_video_that_does_not_open_is_quiet(capfd: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(DeviceError, match=r"video source '/no/such\.mp4' does not open"):
        OpenCVCamera("/no/such.mp4")
    assert capfd.readouterr().err == "", "OpenCV wrote to stderr before the one-line error"


def test_a_recording_that_cannot_be_written_is_quiet(
    tmp_path: Path, capfd: pytest.CaptureFixture[str]
) -> None:
    image = tmp_path / "frame.png"
    assert cv2.imwrite(str(image), np.full((48, 64), 128, np.uint8))
    recorder = RecordingCamera(ImageFileCamera(str(image)), tmp_path / "no" / "dir" / "run.mp4")
    with pytest.raises(DeviceError, match=r"field '--record': cannot write video .*run\.mp4"):
        recorder.grab()
    assert capfd.readouterr().err == "", "OpenCV wrote to stderr before the one-line error"
