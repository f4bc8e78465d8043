"""Camera sources: one small interface (`grab`, `close`) and a recorder for any of them."""

from __future__ import annotations

import contextlib
import logging
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Protocol

import cv2
import numpy as np

from mazelab.errors import DeviceError
from mazelab.vision.types import Calibration, size_text

log = logging.getLogger(__name__)


class Camera(Protocol):
    """Something that gives 8-bit gray frames of the maze."""

    def grab(self) -> np.ndarray:
        """The next frame (uint8, height × width)."""

    def close(self) -> None:
        """Release the device."""


VIDEO_SUFFIXES = (".mp4", ".avi")


@contextlib.contextmanager
def quiet_opencv() -> Iterator[None]:
    """OpenCV's own log silenced meanwhile: where a device or file may fail to open, the
    caller says so in one line, and OpenCV's warnings would come before it."""
    previous = cv2.utils.logging.getLogLevel()
    cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_SILENT)
    try:
        yield
    finally:
        cv2.utils.logging.setLogLevel(previous)


def grab_calibrated(camera: Camera, calibration: Calibration) -> np.ndarray:
    """The camera's next frame; DeviceError if its size is not the calibration's (a camera
    whose resolution changed: every cell found on it would be found on the wrong grid)."""
    frame = camera.grab()
    if not calibration.fits(frame):
        width, height = calibration.image_size
        raise DeviceError(
            f"field '--camera': a {size_text(frame)} frame, the run calibrated on "
            f"{width}x{height} ones (the camera's resolution changed; the run stops, and "
            "--resume calibrates again)"
        )
    return frame


class RecordingCamera:
    """Wraps a camera and writes every grabbed frame to a video file (cv2.VideoWriter).

    An existing file is never written over: the video goes to the first free name of
    FILE-2.mp4, FILE-3.mp4, ... (so a resumed run keeps the first part's recording).
    """

    def __init__(self, source: Camera, path: str | os.PathLike[str], fps: float = 5.0) -> None:
        self.source = source
        self.path = Path(path)
        if self.path.suffix.lower() not in VIDEO_SUFFIXES:
            raise DeviceError(
                f"field '--record': cannot write video {self.path} (allowed: .mp4 or .avi)"
            )
        fourcc = "mp4v" if self.path.suffix.lower() == ".mp4" else "MJPG"
        self._fourcc = cv2.VideoWriter.fourcc(*fourcc)
        self._fps = fps
        self._writer: cv2.VideoWriter | None = None
        self.frames = 0

    def grab(self) -> np.ndarray:
        """Grab from the source, record, return."""
        frame = self.source.grab()
        if self._writer is None:
            self.path = free_path(self.path)
            height, width = frame.shape[:2]
            with quiet_opencv():
                self._writer = cv2.VideoWriter(
                    str(self.path), self._fourcc, self._fps, (width, height), isColor=False
                )
            if not self._writer.isOpened():
                raise DeviceError(
                    f"field '--record': cannot write video {self.path} (allowed: .mp4 or .avi)"
                )
        self._writer.write(frame)
        self.frames += 1
        return frame

    def close(self) -> None:
        """Finish the file and close the source."""
        if self._writer is not None:
            self._writer.release()
            log.info("recorded %d frames to %s", self.frames, self.path)
        self.source.close()


def free_path(path: Path) -> Path:
    """`path` if nothing is there, else the first of PATH-2, PATH-3, ... that is free."""
    if not path.exists():
        return path
    number = 2
    while (candidate := path.with_name(f"{path.stem}-{number}{path.suffix}")).exists():
        number += 1
    log.info("%s exists: recording to %s", path, candidate)
    return candidate
