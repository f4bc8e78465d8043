"""Tracing the tape grid: the model that maps the floor to the image (a homography to ideal
pixels, then the lens), each tape line's points found near where the model puts it, and the
crossings of the lines fitted straight in ideal pixels."""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from mazelab.vision.lens import Lens

SAMPLE_STEP_CELLS = 0.25


@dataclass(frozen=True)
class GridModel:
    """Floor (cells) → ideal pixels by `homography`, → image pixels by `lens`."""

    homography: np.ndarray
    lens: Lens

    def to_image(self, floor: np.ndarray) -> np.ndarray:
        """Floor points (N, 2) → image pixels (N, 2)."""
        ideal = cv2.perspectiveTransform(
            np.asarray(floor, np.float64).reshape(-1, 1, 2), self.homography
        ).reshape(-1, 2)
        return self.lens.distort(ideal)


@dataclass(frozen=True)
class TracedLine:
    """One tape line: vertical (x = index) or horizontal (y = index), its image points."""

    vertical: bool
    index: int
    points: np.ndarray  # (N, 2) image pixels


def _bilinear(image: np.ndarray, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """Sample a float image at sub-pixel points (zero outside)."""
    height, width = image.shape
    x0, y0 = np.floor(xs).astype(int), np.floor(ys).astype(int)
    fx, fy = xs - x0, ys - y0
    inside = (x0 >= 0) & (y0 >= 0) & (x0 + 1 < width) & (y0 + 1 < height)
    x0, y0 = np.clip(x0, 0, width - 2), np.clip(y0, 0, height - 2)
    top = image[y0, x0] * (1 - fx) + image[y0, x0 + 1] * fx
    bottom = image[y0 + 1, x0] * (1 - fx) + image[y0 + 1, x0 + 1] * fx
    values: np.ndarray = np.where(inside, top * (1 - fy) + bottom * fy, 0.0)
    return values


def line_points(
    weights: np.ndarray,
    model: GridModel,
    start: np.ndarray,
    end: np.ndarray,
    half_px: float,
    level: float,
) -> tuple[np.ndarray, np.ndarray]:
    """(points, found): sub-pixel image points on the tape line from floor point `start` to
    `end` (cells), and which samples found tape.

    Every quarter cell along the line the model predicts, the tape's cross-profile is sampled
    over ±half_px and its centroid taken; samples without tape (occluded, missing) are
    dropped.
    """
    length = float(np.linalg.norm(end - start))
    ts = np.arange(0.15, length - 0.15 + 1e-9, SAMPLE_STEP_CELLS) / length
    floor = start + np.outer(ts, end - start)
    along = (end - start) / length
    normal = np.array([-along[1], along[0]])
    here = model.to_image(floor)
    across = model.to_image(floor + normal * 0.05) - here
    across /= np.linalg.norm(across, axis=1, keepdims=True)
    offsets = np.linspace(-half_px, half_px, int(4 * half_px) + 1)
    xs = here[:, :1] + across[:, :1] * offsets
    ys = here[:, 1:] + across[:, 1:] * offsets
    profile = _bilinear(weights, xs, ys)
    total = profile.sum(axis=1)
    found = (profile.max(axis=1) >= level) & (total > 0)
    shift = (profile * offsets).sum(axis=1) / np.where(total > 0, total, 1.0)
    points: np.ndarray = (here + across * shift[:, None])[found]
    return points, found


def trace_grid(
    weights: np.ndarray, model: GridModel, rows: int, cols: int, half_px: float, level: float
) -> list[TracedLine]:
    """Every tape line's points (x = 0..cols, then y = 0..rows)."""
    lines = []
    for k in range(cols + 1):
        start, end = np.array([k, 0.0]), np.array([k, rows * 1.0])
        lines.append(
            TracedLine(True, k, line_points(weights, model, start, end, half_px, level)[0])
        )
    for j in range(rows + 1):
        start, end = np.array([0.0, j]), np.array([cols * 1.0, j])
        lines.append(
            TracedLine(False, j, line_points(weights, model, start, end, half_px, level)[0])
        )
    return lines


def _fit_line(points: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    if len(points) < 4:
        return None
    vx, vy, x0, y0 = cv2.fitLine(points.astype(np.float32), cv2.DIST_HUBER, 0, 0.01, 0.01).ravel()
    return np.array([x0, y0], np.float64), np.array([vx, vy], np.float64)


def crossings(lines: list[TracedLine], lens: Lens) -> tuple[np.ndarray, np.ndarray]:
    """(floor, ideal): the crossings of every pair of fitted vertical and horizontal lines,
    fitted straight in ideal pixels (the lens undone)."""
    fitted = {(line.vertical, line.index): _fit_line(lens.undistort(line.points))
              if len(line.points) else None for line in lines}  # fmt: skip
    floor_pts, ideal_pts = [], []
    for (vertical, k), v_line in fitted.items():
        if not vertical or v_line is None:
            continue
        for (is_vertical, j), h_line in fitted.items():
            if is_vertical or h_line is None:
                continue
            (p, d), (q, e) = v_line, h_line
            matrix = np.array([[d[0], -e[0]], [d[1], -e[1]]])
            if abs(np.linalg.det(matrix)) < 1e-6:
                continue
            t = float(np.linalg.solve(matrix, q - p)[0])
            floor_pts.append((k, j))
            ideal_pts.append((p[0] + t * d[0], p[1] + t * d[1]))
    return np.array(floor_pts, np.float64).reshape(-1, 2), np.array(ideal_pts).reshape(-1, 2)
