"""What a live run hands to its web view: the latest camera frame and detection, its status.

One slot each, overwritten by the run and read by the server: the run never waits for the
view, and a view that falls behind sees only the newest frame (old ones are dropped, the run's
records are in its step log, which the view reads from disk).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from mazelab.vision.camera import Camera
from mazelab.vision.detector import Detector
from mazelab.vision.types import Calibration, Detection


@dataclass(frozen=True)
class Look:
    """One frame the run looked at, and what its detector found in it."""

    number: int
    frame: np.ndarray
    detection: Detection | None


class FeedView(Protocol):
    """What the server reads of a live run: a LiveFeed, or its reader in another process."""

    @property
    def look(self) -> Look | None:
        """The latest look (None before the first)."""

    @property
    def calibration(self) -> Calibration | None:
        """The calibration the run's detector uses."""

    @property
    def status(self) -> str:
        """starting, running, finished or stopped."""

    @property
    def reason(self) -> str:
        """Why the run stopped ('' otherwise)."""


class LiveFeed:
    """The latest look and the run's status; written by the run, read by the view."""

    def __init__(self) -> None:
        self.look: Look | None = None
        self.calibration: Calibration | None = None
        self.status = "starting"
        self.reason = ""

    def publish_frame(self, frame: np.ndarray) -> None:
        """A frame just grabbed (kept by reference: the camera returns a new array each time)."""
        number = 1 if self.look is None else self.look.number + 1
        self.look = Look(number, frame, None)

    def publish_detection(self, detection: Detection) -> None:
        """What the detector found in the latest frame."""
        look = self.look
        if look is not None:
            self.look = Look(look.number, look.frame, detection)

    def set_status(self, status: str, reason: str = "") -> None:
        """running, finished or stopped (with the reason)."""
        self.status, self.reason = status, reason


class FeedCamera:
    """A Camera that also puts every frame it returns into a LiveFeed."""

    def __init__(self, inner: Camera, feed: LiveFeed) -> None:
        self.inner = inner
        self.feed = feed

    def grab(self) -> np.ndarray:
        """One frame (also published)."""
        frame = self.inner.grab()
        self.feed.publish_frame(frame)
        return frame

    def close(self) -> None:
        """Close the inner camera."""
        self.inner.close()


class FeedDetector:
    """A detector that also puts what it found into a LiveFeed (its state is the inner
    detector's)."""

    def __init__(self, inner: Detector, feed: LiveFeed) -> None:
        self.inner = inner
        self.feed = feed

    def __call__(self, frame: np.ndarray, calibration: Calibration) -> Detection:
        """Detect, then publish."""
        detection: Detection = self.inner(frame, calibration)
        self.feed.calibration = calibration
        self.feed.publish_detection(detection)
        return detection

    def state_dict(self) -> dict[str, Any]:
        """The inner detector's state."""
        return self.inner.state_dict()

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore the inner detector's state."""
        self.inner.load_state_dict(state)
