"""Tracking: look for the disc near where it was last seen, the whole grid only if needed."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from mazelab.vision.detect_blob import detect_blob
from mazelab.vision.detect_disc import detect_disc
from mazelab.vision.types import Calibration, Detection

RegionDetector = Callable[[np.ndarray, Calibration, tuple[int, int, int, int] | None], Detection]

WINDOW_CELLS = 1.6  # half-width of the window: one move away, plus the disc and some slack


class TrackingDetector:
    """A detector on a window around the last detection (the robot moves at most one cell
    between looks); falls back to the whole grid when the window holds no disc, or none
    with a confidence of at least `confirm_below`. By default the runs' detector
    (`detect_disc`); `detect_blob` for the earlier one."""

    def __init__(
        self,
        window_cells: float = WINDOW_CELLS,
        detect: RegionDetector = detect_disc,
        confirm_below: float = 0.0,
    ) -> None:
        self.window_cells = window_cells
        self.detect = detect
        self.confirm_below = confirm_below  # a window's find less sure than this: whole grid
        self.last: tuple[float, float] | None = None
        self.full_searches = 0

    def __call__(self, frame: np.ndarray, calibration: Calibration) -> Detection:
        """Detect the disc in `frame`."""
        if self.last is not None:
            found = self.detect(frame, calibration, self._window(frame, calibration, *self.last))
            if found.found and found.confidence >= self.confirm_below:
                self.last = (found.u, found.v)
                return found
            # nothing in the window, or a doubtful find (a window left without the robot
            # holds only tape and cube edges, the brightest of which can pass): the whole
            # grid decides, where the disc outshines them
        self.full_searches += 1
        found = self.detect(frame, calibration, None)
        self.last = (found.u, found.v) if found.found else None
        return found

    def forget(self) -> None:
        """Lose the last position: the next frame is searched whole."""
        self.last = None

    def state_dict(self) -> dict[str, Any]:
        """The last position (image pixels), JSON-ready: where the next window is."""
        return {"last": None if self.last is None else list(self.last)}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Inverse of `state_dict`."""
        last = state["last"]
        self.last = None if last is None else (float(last[0]), float(last[1]))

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


def blob_tracker() -> TrackingDetector:
    """The earlier tracking detector (a global white threshold, `detect_blob`)."""
    return TrackingDetector(detect=detect_blob)
