"""The vision's public entry point: calibrate from frames of a maze, then locate the robot in
each frame — the same calibration and tracking detector the runs use.

    from mazelab.vision import RobotLocator
    locator = RobotLocator(rows=15, cols=15, cell_size_m=0.1524)
    locator.calibrate(frames)            # one gray frame or several (their median is used)
    detection = locator.locate(frame)    # .found, .cell (row, col), .u, .v, .confidence
    detection = locator.locate(frame, heading_rad=math.pi / 2)  # facing north: surer near borders
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from mazelab.maze.model import Maze
from mazelab.vision.calibrate import blocked_cells, calibrate, calibrate_for_maze
from mazelab.vision.detect_disc import TRUSTED_CONFIDENCE, detect_disc
from mazelab.vision.detect_paper import detect_paper
from mazelab.vision.detector import Detector, StatelessDetector
from mazelab.vision.track import TrackingDetector, blob_tracker
from mazelab.vision.types import (
    CAMERA_HEIGHT_M,
    DISC_AHEAD_M,
    DISC_HEIGHT_M,
    Calibration,
    Detection,
    size_text,
)

CONFIRM_BELOW = 0.8  # a tracking window's find less sure than this is checked on the grid


def to_gray(frame: np.ndarray) -> np.ndarray:
    """An 8-bit gray frame from gray or BGR(A) 8-bit pixels (ITU-R 601 weights)."""
    pixels = np.asarray(frame)
    if pixels.dtype != np.uint8:
        raise ValueError(f"expected 8-bit pixels, got {pixels.dtype}")
    if pixels.ndim == 2:
        return pixels
    if pixels.ndim == 3 and pixels.shape[2] in (3, 4):
        b, g, r = (pixels[..., k].astype(np.uint16) for k in range(3))
        gray: np.ndarray = ((29 * b + 150 * g + 77 * r) >> 8).astype(np.uint8)
        return gray
    raise ValueError(f"expected a gray or colour frame, got shape {pixels.shape}")


class RobotLocator:
    """Where the robot is, from an overhead camera's frames of its maze.

    Args:
        rows, cols: the maze's size in cells.
        cell_size_m: a cell's side [m].
        camera_height_m: the camera's height above the floor [m].
        disc_height_m: the height of the disc on the robot's top [m] (its parallax).
        disc_ahead_m: how far the disc stands ahead of the axle at rest [m].
        trusted_confidence: below this a detection is reported as not found.
        lens: estimate the lens's radial distortion from the tape lines.
        blocked: the maze's cubes (rows × cols booleans), to find a camera mounted turned
            or mirrored; None takes the frame as the map has it, north up.
    """

    def __init__(
        self,
        rows: int,
        cols: int,
        cell_size_m: float,
        *,
        camera_height_m: float = CAMERA_HEIGHT_M,
        disc_height_m: float = DISC_HEIGHT_M,
        disc_ahead_m: float = DISC_AHEAD_M,
        trusted_confidence: float = TRUSTED_CONFIDENCE,
        lens: bool = True,
        blocked: np.ndarray | None = None,
    ) -> None:
        self.rows, self.cols, self.cell_size_m = rows, cols, cell_size_m
        self.blocked = blocked  # the maze's cubes (rows × cols): a turned camera is found
        self.camera_height_m, self.disc_height_m = camera_height_m, disc_height_m
        self.disc_ahead_m = disc_ahead_m
        self._heading_rad: float | None = None
        self.lens = lens
        self.trusted = trusted_confidence
        self.tracker = TrackingDetector(detect=self._detect, confirm_below=CONFIRM_BELOW)
        self._calibration: Calibration | None = None

    @classmethod
    def for_maze(cls, maze: Maze, **options: float) -> RobotLocator:
        """A locator for a maze's size and cubes."""
        return cls(
            maze.rows, maze.cols, maze.cell_size_m, blocked=blocked_cells(maze),
            **options,  # type: ignore[arg-type]
        )  # fmt: skip

    @property
    def calibration(self) -> Calibration:
        """The calibration `calibrate` found (ValueError before it ran)."""
        if self._calibration is None:
            raise ValueError("RobotLocator: call calibrate(frames) first")
        return self._calibration

    def calibrate(self, frames: np.ndarray | Sequence[np.ndarray]) -> Calibration:
        """Find the grid, the lens and the camera's nadir from one frame or several (their
        median: a robot that moved between them, flicker and noise drop out); raises
        CalibrationError in one line when the whole grid is not in view."""
        stack = [to_gray(frames)] if isinstance(frames, np.ndarray) else [
            to_gray(f) for f in frames
        ]  # fmt: skip
        if not stack:
            raise ValueError("RobotLocator.calibrate: no frames")
        sizes = sorted({size_text(f) for f in stack})
        if len(sizes) > 1:
            raise ValueError(
                f"RobotLocator.calibrate: frames of different sizes, {', '.join(sizes)} "
                "(allowed: frames of one camera at one resolution)"
            )
        frame = stack[0] if len(stack) == 1 else np.median(np.stack(stack), axis=0).astype(np.uint8)
        self._calibration = calibrate(
            frame, self.rows, self.cols, self.cell_size_m,
            camera_height_m=self.camera_height_m, disc_height_m=self.disc_height_m,
            lens=self.lens, blocked=self.blocked,
        )  # fmt: skip
        self.tracker.forget()
        return self._calibration

    def locate(self, frame: np.ndarray, heading_rad: float | None = None) -> Detection:
        """The robot in `frame` (tracking from the last detection); not found when no disc
        shows or the best one is below the trusted confidence. With the robot's heading
        (yaw [rad], counter-clockwise from east: `Direction.yaw_rad`) the disc's lean is
        taken off and a robot nearer a cell border is still trusted."""
        gray = to_gray(frame)
        if not self.calibration.fits(gray):
            width, height = self.calibration.image_size
            raise ValueError(
                f"RobotLocator.locate: a {size_text(gray)} frame, calibrated on "
                f"{width}x{height} ones (calibrate again when the camera's resolution changes)"
            )
        self._heading_rad = heading_rad
        try:
            return self.tracker(gray, self.calibration)
        finally:
            self._heading_rad = None

    def _detect(
        self, frame: np.ndarray, calibration: Calibration, region: tuple[int, int, int, int] | None
    ) -> Detection:
        return detect_disc(
            frame, calibration, region, trusted=self.trusted,
            heading_rad=self._heading_rad, disc_ahead_m=self.disc_ahead_m,
        )  # fmt: skip


def calibrated_detector(name: str, frame: np.ndarray, maze: Maze) -> tuple[Calibration, Detector]:
    """The calibration from `frame` and the detector a run uses: `disc` (a RobotLocator's
    tracker), `blob` (the earlier tracker) or `paper` (the paper's scan)."""
    if name == "disc":
        locator = RobotLocator.for_maze(maze)
        return locator.calibrate(frame), locator.tracker
    calibration = calibrate_for_maze(frame, maze)
    if name == "blob":
        return calibration, blob_tracker()
    if name == "paper":
        return calibration, StatelessDetector(detect_paper)
    raise ValueError(f"unknown detector {name!r} (allowed: disc, blob, paper)")
