"""Calibration from the image: find the grid of tape in a frame and fit the homography.

It uses only the pixels (the lab's camera has no known matrix): a white top-hat keeps thin
bright tape and drops wide bright things (borders, the disc); the largest such component is
the tape grid; its four corners give a first homography; every tape line is then traced at
sub-pixel accuracy where it shows (cubes and the robot hide parts of it) and fitted; the
lines' crossings give a least-squares homography, refined twice.
"""

from __future__ import annotations

import logging

import cv2
import numpy as np

from mazelab.errors import MazelabError
from mazelab.maze.model import Maze
from mazelab.vision.types import CAMERA_HEIGHT_M, DISC_HEIGHT_M, Calibration

log = logging.getLogger(__name__)
TOPHAT_KERNEL_PX = 5  # wider than tape (1-2 px at 512x480), narrower than a 2x4 border
MIN_CROSSINGS = 12  # or every inner crossing of a small maze (its outer tape is under the borders)
MIN_PIECE_PX = 20  # bright specks smaller than this are noise, not tape


class CalibrationError(MazelabError):
    """The grid could not be found in the frame."""


def tape_response(frame: np.ndarray) -> np.ndarray:
    """Thin bright structures (tape lines) as a float image; wide bright areas suppressed."""
    size = max(TOPHAT_KERNEL_PX, round(frame.shape[1] / 100) | 1)
    kernel = cv2.getStructuringElement(cv2.MORPH_RECT, (size, size))
    response: np.ndarray = cv2.morphologyEx(frame, cv2.MORPH_TOPHAT, kernel).astype(np.float32)
    return response


def _order(quad: np.ndarray) -> np.ndarray:
    centre = quad.mean(axis=0)
    ordered = sorted(quad, key=lambda p: np.arctan2(p[1] - centre[1], p[0] - centre[0]))
    # image y grows downward: atan2 order from −π is NW(−135°), NE(−45°), SE(45°), SW(135°)
    return np.array(ordered, dtype=np.float64)


def _corner_guesses(mask: np.ndarray) -> list[np.ndarray]:
    """Candidate outer corners (NW, NE, SE, SW) of the tape: every thin bright component
    longer than a speck (cubes cut the grid into pieces).

    The hull's quadrilateral follows perspective; the minimum-area rectangle survives a corner
    hidden by the robot or a cube. Both are tried; the refinement keeps the better.
    """
    count, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    pieces = [k for k in range(1, count) if stats[k, cv2.CC_STAT_AREA] >= MIN_PIECE_PX]
    if not pieces:
        raise CalibrationError("no tape grid in the frame (nothing bright and thin)")
    points = np.column_stack(np.nonzero(np.isin(labels, pieces))[::-1]).astype(np.float32)
    guesses = [_order(cv2.boxPoints(cv2.minAreaRect(points)))]
    hull = cv2.convexHull(points)
    quad = cv2.approxPolyDP(hull, 0.02 * cv2.arcLength(hull, True), True).reshape(-1, 2)
    if len(quad) == 4:
        guesses.append(_order(quad.astype(np.float64)))
    return guesses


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


def _apply(homography: np.ndarray, points: np.ndarray) -> np.ndarray:
    mapped: np.ndarray = cv2.perspectiveTransform(
        points.reshape(-1, 1, 2).astype(np.float64), homography
    ).reshape(-1, 2)
    return mapped


def _line_points(
    weights: np.ndarray,
    homography: np.ndarray,
    start: np.ndarray,
    end: np.ndarray,
    half_px: float,
    level: float,
) -> np.ndarray:
    """Sub-pixel points on the tape line from floor point `start` to `end` (cells).

    Along the predicted line every quarter cell, the tape's cross-profile is sampled over
    ±half_px and its centroid taken; samples without tape (occluded, missing) are dropped.
    """
    length = float(np.linalg.norm(end - start))
    ts = np.arange(0.15, length - 0.15 + 1e-9, 0.25) / length
    floor = start + np.outer(ts, end - start)
    along = (end - start) / length
    normal = np.array([-along[1], along[0]])
    here = _apply(homography, floor)
    across = _apply(homography, floor + normal * 0.05) - here
    across /= np.linalg.norm(across, axis=1, keepdims=True)
    offsets = np.linspace(-half_px, half_px, int(4 * half_px) + 1)
    xs = here[:, :1] + across[:, :1] * offsets
    ys = here[:, 1:] + across[:, 1:] * offsets
    profile = _bilinear(weights, xs, ys)
    total = profile.sum(axis=1)
    good = (profile.max(axis=1) >= level) & (total > 0)
    shift = (profile * offsets).sum(axis=1) / np.where(total > 0, total, 1.0)
    points: np.ndarray = (here + across * shift[:, None])[good]
    return points


def _fit_line(points: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    if len(points) < 4:
        return None
    vx, vy, x0, y0 = cv2.fitLine(points.astype(np.float32), cv2.DIST_HUBER, 0, 0.01, 0.01).ravel()
    return np.array([x0, y0], np.float64), np.array([vx, vy], np.float64)


def _fit_grid(
    weights: np.ndarray, homography: np.ndarray, rows: int, cols: int, half_px: float, level: float
) -> tuple[list[tuple[int, int]], list[tuple[float, float]]]:
    """Fit every tape line that shows; their crossings as (floor, image) correspondences."""
    vertical = {
        k: _fit_line(
            _line_points(
                weights, homography, np.array([k, 0.0]), np.array([k, rows * 1.0]), half_px, level
            )
        )
        for k in range(cols + 1)
    }
    horizontal = {
        j: _fit_line(
            _line_points(
                weights, homography, np.array([0.0, j]), np.array([cols * 1.0, j]), half_px, level
            )
        )
        for j in range(rows + 1)
    }
    floor_pts, image_pts = [], []
    for k, v_line in vertical.items():
        for j, h_line in horizontal.items():
            if v_line is None or h_line is None:
                continue
            (p, d), (q, e) = v_line, h_line
            matrix = np.array([[d[0], -e[0]], [d[1], -e[1]]])
            if abs(np.linalg.det(matrix)) < 1e-6:
                continue
            t = float(np.linalg.solve(matrix, q - p)[0])
            floor_pts.append((k, j))
            image_pts.append((float(p[0] + t * d[0]), float(p[1] + t * d[1])))
    return floor_pts, image_pts


def calibrate(
    frame: np.ndarray,
    rows: int,
    cols: int,
    cell_size_m: float,
    *,
    camera_height_m: float = CAMERA_HEIGHT_M,
    disc_height_m: float = DISC_HEIGHT_M,
) -> Calibration:
    """Find the rows × cols grid of tape in an 8-bit gray frame; raise CalibrationError if not."""
    if frame.ndim != 2 or frame.dtype != np.uint8:
        raise CalibrationError(f"expected an 8-bit gray frame, got {frame.dtype} {frame.shape}")
    response = tape_response(frame)
    otsu = float(cv2.threshold(response.astype(np.uint8), 0, 255, cv2.THRESH_OTSU)[0])
    level = max(20.0, otsu, 0.5 * float(np.percentile(response, 99.5)))
    mask = (response >= level).astype(np.uint8)
    weights = np.where(response >= level, response, 0.0).astype(np.float64)
    floor_corners = np.array([[0, 0], [cols, 0], [cols, rows], [0, rows]], dtype=np.float32)
    best: tuple[np.ndarray, list[tuple[int, int]], list[tuple[float, float]], np.ndarray] | None = (
        None
    )
    needed = min(MIN_CROSSINGS, max(4, (rows - 1) * (cols - 1)))
    for corners in _corner_guesses(mask):
        homography = cv2.getPerspectiveTransform(floor_corners, corners.astype(np.float32))
        cell_px = float(np.linalg.norm(corners[1] - corners[0])) / cols
        half = max(2.0, cell_px * 0.2)
        for _ in range(3):
            floor_pts, image_pts = _fit_grid(weights, homography, rows, cols, half, level)
            if len(floor_pts) < needed:
                break
            fitted, inliers = cv2.findHomography(
                np.array(floor_pts, np.float64), np.array(image_pts, np.float64), cv2.RANSAC, 1.5
            )
            if fitted is None:
                break
            homography = fitted
            if best is None or int(inliers.sum()) > int(best[3].sum()):
                best = (homography, floor_pts, image_pts, inliers)
    if best is None:
        raise CalibrationError(
            f"found too few tape crossings of {(rows + 1) * (cols + 1)} "
            f"(is it a {rows}x{cols} maze, and is the whole grid in view?)"
        )
    homography, floor_pts, image_pts, inliers = best
    keep = inliers.ravel().astype(bool)
    fp, ip = np.array(floor_pts, np.float64)[keep], np.array(image_pts, np.float64)[keep]
    homography, _ = cv2.findHomography(fp, ip, 0)
    projected = cv2.perspectiveTransform(fp.reshape(-1, 1, 2), homography).reshape(-1, 2)
    rms = float(np.sqrt(np.mean(np.sum((projected - ip) ** 2, axis=1))))
    height, width = frame.shape
    log.info("calibrated on %d crossings, rms %.3f px", len(fp), rms)
    return Calibration(
        rows=rows,
        cols=cols,
        cell_size_m=cell_size_m,
        floor_to_image=homography,
        image_size=(width, height),
        camera_height_m=camera_height_m,
        disc_height_m=disc_height_m,
        rms_px=rms,
        points=len(fp),
    )


def calibrate_for_maze(frame: np.ndarray, maze: Maze, **kwargs: float) -> Calibration:
    """`calibrate` with the maze's size."""
    return calibrate(frame, maze.rows, maze.cols, maze.cell_size_m, **kwargs)
