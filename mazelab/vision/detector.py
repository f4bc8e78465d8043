"""What the runs call a detector: it finds the robot's disc in a frame, and what it keeps
between frames (a tracker's window) it saves and restores itself, for checkpoints."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol

import numpy as np

from mazelab.vision.types import Calibration, Detection

FrameDetector = Callable[[np.ndarray, Calibration], Detection]


class Detector(Protocol):
    """A detector with state: called on each frame; `state_dict` is JSON-ready."""

    def __call__(self, frame: np.ndarray, calibration: Calibration) -> Detection:
        """The robot in `frame`, or not found."""
        ...

    def state_dict(self) -> dict[str, Any]:
        """What it keeps between frames."""
        ...

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Inverse of `state_dict`."""
        ...


class StatelessDetector:
    """A detector that keeps nothing between frames (the paper's scan): its state is empty."""

    def __init__(self, detect: FrameDetector) -> None:
        self.detect = detect

    def __call__(self, frame: np.ndarray, calibration: Calibration) -> Detection:
        """Detect in `frame`."""
        return self.detect(frame, calibration)

    def state_dict(self) -> dict[str, Any]:
        """Nothing."""
        return {}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Nothing to restore."""
