"""Wrappers that time how long the host waits on the robot and on the camera, so that the
host's own time per step can be told apart from the robot's (or the twin's) and the
camera's (or the renderer's); and how much of the host's own time finding the robot in the
frames takes."""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from mazelab.interface.sight import Detector
from mazelab.link.port import Link
from mazelab.vision.camera import Camera
from mazelab.vision.types import Calibration, Detection


class TimedLink:
    """A Link that adds the wall time spent inside `read` and `write` to `waited_s`."""

    def __init__(self, inner: Link) -> None:
        self.inner = inner
        self.baud = inner.baud
        self.waited_s = 0.0

    def write(self, data: bytes) -> None:
        """Send (timed)."""
        started = time.perf_counter()
        try:
            self.inner.write(data)
        finally:
            self.waited_s += time.perf_counter() - started

    def read(self, timeout_s: float, size: int = 1) -> bytes:
        """Receive (timed)."""
        started = time.perf_counter()
        try:
            return self.inner.read(timeout_s, size)
        finally:
            self.waited_s += time.perf_counter() - started

    def now_s(self) -> float:
        """The inner link's clock."""
        return self.inner.now_s()

    def close(self) -> None:
        """Close the inner link."""
        self.inner.close()


class TimedCamera:
    """A Camera that adds the wall time spent inside `grab` to `waited_s`."""

    def __init__(self, inner: Camera) -> None:
        self.inner = inner
        self.waited_s = 0.0

    def grab(self) -> np.ndarray:
        """One frame (timed)."""
        started = time.perf_counter()
        try:
            return self.inner.grab()
        finally:
            self.waited_s += time.perf_counter() - started

    def close(self) -> None:
        """Close the inner camera."""
        self.inner.close()


class TimedDetector:
    """A detector that adds the wall time spent inside it to `spent_s` (host time, not
    waiting: it is the host's own work); its state is the inner detector's."""

    def __init__(self, inner: Detector) -> None:
        self.inner = inner
        self.spent_s = 0.0

    def __call__(self, frame: np.ndarray, calibration: Calibration) -> Detection:
        """Detect (timed)."""
        started = time.perf_counter()
        try:
            return self.inner(frame, calibration)
        finally:
            self.spent_s += time.perf_counter() - started

    def state_dict(self) -> dict[str, Any]:
        """The inner detector's state."""
        return self.inner.state_dict()

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore the inner detector's state."""
        self.inner.load_state_dict(state)
