"""What vision reports: a detection, and the image-to-maze calibration it needs."""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mazelab.directions import Cell
from mazelab.maze.model import INCH_M
from mazelab.state_keys import by_name
from mazelab.vision.lens import Lens

CAMERA_HEIGHT_M = 120 * INCH_M  # paper 3.2: 10 feet above the centre of the maze
DISC_HEIGHT_M = 6 * INCH_M  # the white disc on top of the 6-inch robot
DISC_DIAMETER_M = 4 * INCH_M
# At rest the robot leans back onto its rear caster, so its disc seen from above stands this
# far ahead of the robot's centre, its axle (negative: behind). Measured on the twin against
# its true pose (tests/twin/test_camera_flaws.py); on a lab robot, against a mark under the axle.
DISC_AHEAD_M = -0.00215


@dataclass(frozen=True)
class Detection:
    """The robot's disc in one frame: image position (OpenCV pixels), maze cell, confidence."""

    found: bool
    u: float = math.nan
    v: float = math.nan
    cell: Cell | None = None
    confidence: float = 0.0

    @classmethod
    def not_found(cls) -> Detection:
        """No robot in the frame."""
        return cls(False)

    def as_dict(self) -> dict[str, Any]:
        """A found detection, JSON-ready: u, v, cell (or None) and confidence."""
        cell = None if self.cell is None else list(self.cell)
        return {"u": self.u, "v": self.v, "cell": cell, "confidence": self.confidence}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any] | Sequence[Any]) -> Detection:
        """Inverse of `as_dict` (also 0.10.0's list: [u, v, cell, confidence])."""
        data = by_name(data, ("u", "v", "cell", "confidence"))
        cell = data["cell"]
        return cls(
            True, float(data["u"]), float(data["v"]),
            None if cell is None else (int(cell[0]), int(cell[1])), float(data["confidence"]),
        )  # fmt: skip


AS_MAPPED = "as mapped"  # a frame that shows the maze as its map has it, north up


@dataclass(frozen=True)
class Calibration:
    """Image ↔ maze-floor mapping found from the image itself.

    Floor coordinates are in cells: x east from the west edge, y south from the north edge.
    `floor_to_image` is a 3×3 homography to ideal (undistorted) pixels, which `lens` maps to
    the image's; pixels follow OpenCV (pixel centres at integers). The disc sits
    `disc_height_m` above the floor, seen from `camera_height_m`: its floor position is pulled
    toward the camera's nadir by (H − h) / H. The nadir is `camera_floor_xy` when the
    calibration found the camera's pose, else the floor point at the image centre.
    """

    rows: int
    cols: int
    cell_size_m: float
    floor_to_image: np.ndarray
    image_size: tuple[int, int]  # (width, height)
    camera_height_m: float = CAMERA_HEIGHT_M
    disc_height_m: float = DISC_HEIGHT_M
    rms_px: float = 0.0
    points: int = 0
    lens: Lens = field(default_factory=Lens)
    camera_floor_xy: tuple[float, float] | None = None
    seen_as: str = AS_MAPPED  # how the frame shows the maze: turned or mirrored (orientation)
    lines_on_tape: float | None = None  # share of the free inner lines showing tape (grid_view)
    inner_fit_gap_cells: float | None = None  # the inner crossings' own fit apart from it

    def fits(self, frame: np.ndarray) -> bool:
        """Whether `frame` (gray or colour) has the size this calibration was found on."""
        width, height = self.image_size
        return frame.shape[:2] == (height, width)

    @functools.cached_property
    def image_to_floor(self) -> np.ndarray:
        """The inverse homography (computed once)."""
        inverse: np.ndarray = np.linalg.inv(self.floor_to_image)
        return inverse

    def to_image(self, x: float, y: float) -> tuple[float, float]:
        """Floor point (cells) → image pixel."""
        p = self.floor_to_image @ np.array([x, y, 1.0])
        u, v = float(p[0] / p[2]), float(p[1] / p[2])
        if self.lens.is_pinhole:
            return u, v
        d = self.lens.distort(np.array([u, v]))
        return float(d[0]), float(d[1])

    def to_floor(self, u: float, v: float) -> tuple[float, float]:
        """Image pixel → floor point (cells), for something lying on the floor."""
        if not self.lens.is_pinhole:
            ideal = self.lens.undistort(np.array([u, v]))
            u, v = float(ideal[0]), float(ideal[1])
        return _project(self._image_to_floor_entries, u, v)

    @functools.cached_property
    def _floor_to_image_entries(self) -> tuple[float, ...]:
        """The homography's entries as floats (one point's sums without numpy)."""
        return tuple(float(v) for v in np.asarray(self.floor_to_image).ravel())

    @functools.cached_property
    def _image_to_floor_entries(self) -> tuple[float, ...]:
        """The inverse homography's entries as floats."""
        return tuple(float(x) for x in self.image_to_floor.ravel())

    def nadir(self) -> tuple[float, float]:
        """The floor point under the camera: from its pose, else where the image centre
        looks."""
        return self._nadir

    @functools.cached_property
    def _nadir(self) -> tuple[float, float]:
        if self.camera_floor_xy is not None:
            return self.camera_floor_xy
        width, height = self.image_size
        return self.to_floor((width - 1) / 2, (height - 1) / 2)

    def disc_floor_point(self, u: float, v: float) -> tuple[float, float]:
        """Where on the floor (cells) a disc seen at (u, v) stands, parallax removed."""
        x, y = self.to_floor(u, v)
        nx, ny = self.nadir()
        k = (self.camera_height_m - self.disc_height_m) / self.camera_height_m
        return nx + (x - nx) * k, ny + (y - ny) * k

    def disc_floor_points(self, us: np.ndarray, vs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """`disc_floor_point` for arrays of pixels."""
        points = np.stack([np.ravel(us), np.ravel(vs)], axis=1).astype(np.float64)
        ideal = self.lens.undistort(points)
        homo = np.column_stack([ideal, np.ones(len(ideal))]) @ self.image_to_floor.T
        x, y = homo[:, 0] / homo[:, 2], homo[:, 1] / homo[:, 2]
        nx, ny = self.nadir()
        k = (self.camera_height_m - self.disc_height_m) / self.camera_height_m
        shape = np.shape(us)
        return (nx + (x - nx) * k).reshape(shape), (ny + (y - ny) * k).reshape(shape)

    @functools.cached_property
    def disc_on_grid(self) -> np.ndarray:
        """Per pixel of the image, whether a disc seen there stands where the robot can be
        (over the grid, clear of its walls; a bool image: the detector looks only there)."""
        width, height = self.image_size
        us, vs = np.meshgrid(
            np.arange(width, dtype=np.float64), np.arange(height, dtype=np.float64)
        )
        x, y = self.disc_floor_points(us, vs)
        # the walls keep the robot's centre a body radius (wider than the disc's) from the
        # edge: a bright thing nearer the edge is the border, not the disc (0.1 cell slack)
        margin = DISC_DIAMETER_M / 2 / self.cell_size_m - 0.1
        inside: np.ndarray = (x > margin) & (x < self.cols - margin)
        inside &= (y > margin) & (y < self.rows - margin)
        return inside

    def disc_on_grid_sampled(self, step: int, y0: int, x0: int) -> np.ndarray:
        """`disc_on_grid` as 0/1 bytes, every `step`-th pixel from (x0, y0) on (what a detector
        rating at 1/`step` resolution sees): one contiguous copy per phase, kept."""
        key = (step, y0 % step, x0 % step)
        sampled = self._disc_on_grid_sampled.get(key)
        if sampled is None:
            sampled = self._disc_on_grid_sampled[key] = np.ascontiguousarray(
                self.disc_on_grid[key[1] :: step, key[2] :: step], dtype=np.uint8
            )
        return sampled[y0 // step :, x0 // step :]

    @functools.cached_property
    def _disc_on_grid_sampled(self) -> dict[tuple[int, int, int], np.ndarray]:
        return {}

    def cell_of_disc(self, u: float, v: float) -> Cell | None:
        """The maze cell under a disc seen at (u, v), or None outside the grid."""
        return self.cell_at_floor(*self.disc_floor_point(u, v))

    def cell_at_floor(self, x: float, y: float) -> Cell | None:
        """The maze cell at floor point (x, y) [cells], or None outside the grid."""
        row, col = math.floor(y), math.floor(x)
        if 0 <= row < self.rows and 0 <= col < self.cols:
            return (row, col)
        return None

    def search_region(self) -> tuple[int, int, int, int]:
        """(x0, x1, y0, y1): where a disc on the grid can appear (the grid, widened for
        parallax and half a cell)."""
        return self._search_region

    @functools.cached_property
    def _search_region(self) -> tuple[int, int, int, int]:
        k = self.camera_height_m / (self.camera_height_m - self.disc_height_m)
        nx, ny = self.nadir()
        corners = [
            (-0.5, -0.5),
            (self.cols + 0.5, -0.5),
            (self.cols + 0.5, self.rows + 0.5),
            (-0.5, self.rows + 0.5),
        ]
        pts = [self.to_image(nx + (x - nx) * k, ny + (y - ny) * k) for x, y in corners]
        width, height = self.image_size
        xs, ys = [p[0] for p in pts], [p[1] for p in pts]
        return (
            max(0, math.floor(min(xs))),
            min(width, math.ceil(max(xs)) + 1),
            max(0, math.floor(min(ys))),
            min(height, math.ceil(max(ys)) + 1),
        )

    def pixels_per_cell(self) -> float:
        """Mean side of a cell in pixels near the middle of the grid."""
        return self._pixels_per_cell

    @functools.cached_property
    def _pixels_per_cell(self) -> float:
        cx, cy = self.cols / 2, self.rows / 2
        a, b, c = self.to_image(cx, cy), self.to_image(cx + 1, cy), self.to_image(cx, cy + 1)
        return (math.dist(a, b) + math.dist(a, c)) / 2

    def disc_radius_px(self) -> float:
        """Expected radius of the disc in the image."""
        return self._disc_radius_px

    @functools.cached_property
    def _disc_radius_px(self) -> float:
        scale = self.camera_height_m / (self.camera_height_m - self.disc_height_m)
        return self.pixels_per_cell() * DISC_DIAMETER_M / 2 / self.cell_size_m * scale

    def disc_radius_px_at(self, x: float, y: float) -> float:
        """Expected radius in the image of the disc standing on floor point (x, y) [cells]
        (tilt and lens make it vary across the image)."""
        h = self._floor_to_image_entries  # pixels of an ideal (pinhole) lens first
        a, b, c = (_project(h, px, py) for px, py in ((x, y), (x + 0.1, y), (x, y + 0.1)))
        if not self.lens.is_pinhole:
            a, b, c = self.lens.distort(np.array([a, b, c]))
        cell_px = (math.dist(a, b) + math.dist(a, c)) / 2 / 0.1
        scale = self.camera_height_m / (self.camera_height_m - self.disc_height_m)
        return cell_px * DISC_DIAMETER_M / 2 / self.cell_size_m * scale


def size_text(frame: np.ndarray) -> str:
    """A frame's size as "WIDTHxHEIGHT"."""
    return f"{frame.shape[1]}x{frame.shape[0]}"


def _project(h: tuple[float, ...], x: float, y: float) -> tuple[float, float]:
    """The point (x, y) through the homography with row-major entries `h`."""
    a, b, c, d, e, f, g, k, i = h
    w = g * x + k * y + i
    return (a * x + b * y + c) / w, (d * x + e * y + f) / w


def white_threshold(frame: np.ndarray, share: float = 0.8) -> float:
    """A gray level between the floor (median) and the whites (99.5th percentile), read off
    the histogram of every other pixel of every other row."""
    counts = np.bincount(frame[::2, ::2].ravel(), minlength=256)
    cumulative = np.cumsum(counts)
    total = float(cumulative[-1])
    floor = float(np.searchsorted(cumulative, 0.5 * total))
    white = float(np.searchsorted(cumulative, 0.995 * total))
    return floor + share * max(white - floor, 1.0)
