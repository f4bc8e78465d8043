"""Tracking: look for the disc near where it was last seen, the whole grid only if needed."""

from __future__ import annotations

import math

import numpy as np

from mazelab.vision.detect_blob import detect_blob
from mazelab.vision.types import Calibration, Detection

WINDOW_CELLS = 1.6  # half-width of the window: one move away, plus the disc and some slack


class TrackingDetector:
    """The blob detector on a window around the last detection (the robot moves at most one
    cell between looks); falls back to the whole grid when the window holds no disc."""

    def __init__(self, window_cells: float = WINDOW_CELLS) -> None:
        self.window_cells = window_cells
        self.last: tuple[float, float] | None = None
        self.full_searches = 0

    def __call__(self, frame: np.ndarray, calibration: Calibration) -> Detection:
        """Detect the disc in `frame`."""
        if self.last is not None:
            found = detect_blob(frame, calibration, self._window(frame, calibration, *self.last))
            if found.found:
                self.last = (found.u, found.v)
                return found
        self.full_searches += 1
        found = detect_blob(frame, calibration)
        self.last = (found.u, found.v) if found.found else None
        return found

    def _window(
        self, frame: np.ndarray, calibration: Calibration, u: float, v: float
    ) -> tuple[int, int, int, int]:
        half = self.window_cells * calibration.pixels_per_cell() + calibration.disc_radius_px()
        height, width = frame.shape[:2]
        return (
            max(0, math.floor(u - half)),
            min(width, math.ceil(u + half) + 1),
            max(0, math.floor(v - half)),
            min(height, math.ceil(v + half) + 1),
        )
