"""Where the camera is, from the floor-to-image homography: the nadir (the floor point under
the camera), which the parallax correction needs once the camera is tilted.

A pinhole with square pixels and its principal point at the image centre; the focal length
is the one that puts the camera at its known height (a tape measure's figure, 10 ft in the
paper) — the homography alone fixes it poorly when the camera looks nearly straight down.
"""

from __future__ import annotations

import logging

import numpy as np

log = logging.getLogger(__name__)
ITERATIONS = 6
MAX_TILT_DEG = 30.0


def camera_centre(
    homography: np.ndarray, image_size: tuple[int, int], focal_px: float
) -> tuple[np.ndarray, float]:
    """(camera centre in floor cells (x, y, z), tilt [deg]) for a focal length."""
    width, height = image_size
    k = np.array([[focal_px, 0, (width - 1) / 2], [0, focal_px, (height - 1) / 2], [0, 0, 1.0]])
    m = np.linalg.inv(k) @ homography
    scale = 2.0 / (np.linalg.norm(m[:, 0]) + np.linalg.norm(m[:, 1]))
    if m[2, 2] * scale < 0:  # the floor is in front of the camera
        scale = -scale
    r1, r2, t = m[:, 0] * scale, m[:, 1] * scale, m[:, 2] * scale
    u, _, vt = np.linalg.svd(np.column_stack([r1, r2, np.cross(r1, r2)]))
    rotation = u @ vt
    centre = -rotation.T @ t
    tilt = float(np.degrees(np.arccos(min(1.0, abs(rotation[2, 2])))))
    return centre, tilt


def camera_floor_point(
    homography: np.ndarray, image_size: tuple[int, int], cell_size_m: float, camera_height_m: float
) -> tuple[float, float] | None:
    """The nadir (cells), or None when the pose does not come out plausible."""
    width, height = image_size
    centre_floor = np.linalg.inv(homography) @ np.array([(width - 1) / 2, (height - 1) / 2, 1.0])
    x, y = centre_floor[:2] / centre_floor[2]
    a = homography @ np.array([x, y, 1.0])
    b = homography @ np.array([x + 1, y, 1.0])
    c = homography @ np.array([x, y + 1, 1.0])
    cell_px = (
        np.linalg.norm(b[:2] / b[2] - a[:2] / a[2]) + np.linalg.norm(c[:2] / c[2] - a[:2] / a[2])
    ) / 2
    height_cells = camera_height_m / cell_size_m
    focal = float(cell_px * height_cells)
    for _ in range(ITERATIONS):
        centre, tilt = camera_centre(homography, image_size, focal)
        if not np.isfinite(centre).all() or abs(centre[2]) < 1e-9:
            return None
        focal *= height_cells / abs(float(centre[2]))
    if tilt > MAX_TILT_DEG:
        log.warning(
            "camera pose: tilt %.1f deg is implausible; parallax from the image centre", tilt
        )
        return None
    return float(centre[0]), float(centre[1])
