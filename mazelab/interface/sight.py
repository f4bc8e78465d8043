"""What the overhead camera says of the robot (paper §3.2): the cell it sees it in, how far
off that cell's centre it stands, and the last look, which holds while no command has moved
the robot since."""

from __future__ import annotations

import math
from typing import Any

from mazelab.directions import Cell, Direction
from mazelab.vision.camera import Camera, grab_calibrated
from mazelab.vision.detector import Detector
from mazelab.vision.types import Calibration, Detection

__all__ = ["LOOK_ATTEMPTS", "Detector", "Sight"]
LOOK_ATTEMPTS = 3


class Sight:
    """Looks for the robot in one camera's frames.

    Args:
        camera: where the frames come from (grabbed at the calibration's size).
        calibration: the image-to-floor mapping the detector and the offsets use.
        detector: finds the robot's disc in a frame (a trusted detection or not found); its
            state (a tracker's window) is saved with the rest of the sight.
    """

    def __init__(self, camera: Camera, calibration: Calibration, detector: Detector) -> None:
        self.camera = camera
        self.calibration = calibration
        self.detector = detector
        self.last_detection: Detection | None = None
        self.fresh_look = False  # no command since last_detection was taken
        self.refused: Detection | None = None  # the last frame's (why a look found no cell)

    def look(self) -> Cell | None:
        """The cell the camera sees the robot in (a few frames if it is not found at once).
        No command since the last look: the robot has not moved, that look still holds."""
        if self.fresh_look and self.last_detection is not None:
            return self.last_detection.cell
        for _ in range(LOOK_ATTEMPTS):
            detection = self.refused = self.detector(
                grab_calibrated(self.camera, self.calibration), self.calibration
            )
            if detection.found and detection.cell is not None:
                self.last_detection = detection
                self.fresh_look = True
                return detection.cell
        return None

    def moved(self) -> None:
        """A command went out (or a hand lifted the robot): the last look no longer holds."""
        self.fresh_look = False

    def offset_in_cell(self) -> tuple[float, float]:
        """How far (in cells, east and south) the last seen disc is from its cell's centre."""
        det = self.last_detection
        if det is None or det.cell is None:
            return 0.0, 0.0
        x, y = self.calibration.disc_floor_point(det.u, det.v)
        return x - (det.cell[1] + 0.5), y - (det.cell[0] + 0.5)

    def refused_floor_point(self) -> tuple[float, float] | None:
        """Where on the floor (cells east and south of the maze's north-west corner) the last
        look saw a disc it would not place in a cell; None if it saw no disc."""
        det = self.refused
        if det is None or math.isnan(det.u):
            return None
        return self.calibration.disc_floor_point(det.u, det.v)

    def offset_toward(self, direction: Direction) -> float:
        """How far (cells) the last seen disc stands from its cell centre toward `direction`."""
        dx, dy = self.offset_in_cell()
        dr, dc = direction.delta
        return dx * dc + dy * dr

    def seen_in_a_cell(self) -> bool:
        """Whether the last look placed the disc in a cell."""
        return self.last_detection is not None and self.last_detection.cell is not None

    def near_centre(self, cells: float) -> bool:
        """Whether the last seen disc was within `cells` of its cell's centre on both axes."""
        dx, dy = self.offset_in_cell()
        return self.last_detection is not None and abs(dx) <= cells and abs(dy) <= cells

    def state_dict(self) -> dict[str, Any]:
        """The last look and the detector's state (a resumed run looks where this one would)."""
        det = self.last_detection
        return {
            "last": None if det is None else det.as_dict(),
            "fresh": self.fresh_look,
            "detector": self.detector.state_dict(),
        }

    def load_state_dict(self, data: dict[str, Any]) -> None:
        """Inverse of `state_dict` (also 0.10.0's, which kept a tracker's window as
        `tracker`: None or [u, v])."""
        last = data["last"]
        self.last_detection = None if last is None else Detection.from_dict(last)
        self.fresh_look = bool(data["fresh"])
        if "detector" in data:
            self.detector.load_state_dict(data["detector"])
        elif "last" in self.detector.state_dict():  # a tracker, saved by 0.10.0
            self.detector.load_state_dict({"last": data["tracker"]})
