"""The lens model and the camera pose, against synthetic oracles: a known distortion must be
recovered from points on straight lines, and a known camera's nadir from its homography."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mazelab.vision.camera_pose import camera_floor_point
from mazelab.vision.lens import Lens, estimate_lens, straightness


def test_undistort_inverts_distort() -> None:
    lens = Lens.for_image(512, 480, k1=-0.2, k2=0.05)
    points = np.random.default_rng(0).uniform([0, 0], [512, 480], (200, 2))
    back = lens.undistort(lens.distort(points))
    assert np.abs(back - points).max() < 1e-4, "undistort(distort(p)) is not p [px]"


def _grid_lines(lens: Lens) -> list[np.ndarray]:
    """Points on a 9×9 grid of straight lines, as the lens shows them."""
    lines = []
    for k in np.linspace(60, 450, 9):
        along = np.linspace(40, 440, 30)
        lines.append(lens.distort(np.column_stack([np.full(30, k), along])))
        lines.append(lens.distort(np.column_stack([along, np.full(30, k * 480 / 512)])))
    return lines


@pytest.mark.parametrize(("k1", "k2"), [(-0.09, 0.0), (0.07, 0.0), (-0.06, 0.02)])
def test_a_known_distortion_is_recovered_from_straight_lines(k1: float, k2: float) -> None:
    truth = Lens.for_image(512, 480, k1, k2)
    lines = _grid_lines(truth)
    found = estimate_lens(Lens.for_image(512, 480), lines)
    assert straightness(found, lines) < 0.01, "the estimated lens leaves the lines bent"
    probe = np.array([[20.0, 20.0], [500.0, 460.0], [256.0, 20.0]])
    error = np.abs(found.distort(probe) - truth.distort(probe)).max()
    assert error < 0.5, f"k1 {found.k1:+.4f} k2 {found.k2:+.4f}: corners {error:.2f} px off"


def test_straight_lines_give_a_pinhole() -> None:
    lines = _grid_lines(Lens.for_image(512, 480))
    found = estimate_lens(Lens.for_image(512, 480), lines)
    assert found.is_pinhole, f"straight lines gave k1 {found.k1}, k2 {found.k2}"


def _homography(
    eye: np.ndarray, tilt_deg: float, focal: float, size: tuple[int, int]
) -> np.ndarray:
    """Floor (cells, x east, y south, z up) → pixels of a camera at `eye` tilted about x."""
    width, height = size
    k = np.array([[focal, 0, (width - 1) / 2], [0, focal, (height - 1) / 2], [0, 0, 1.0]])
    t = math.radians(tilt_deg)
    down = np.array([[1, 0, 0], [0, -1, 0], [0, 0, -1.0]])  # looking down, image y south
    tilt = np.array([[1, 0, 0], [0, math.cos(t), -math.sin(t)], [0, math.sin(t), math.cos(t)]])
    rotation = tilt @ down
    translation = -rotation @ eye
    homography: np.ndarray = k @ np.column_stack([rotation[:, 0], rotation[:, 1], translation])
    return homography


@pytest.mark.parametrize("tilt_deg", [0.0, 4.0, 10.0])
def test_the_nadir_comes_back_from_the_homography(tilt_deg: float) -> None:
    eye = np.array([6.3, 8.2, 20.0])  # cells: 20 cells up
    homography = _homography(eye, tilt_deg, 600.0, (512, 480))
    nadir = camera_floor_point(homography, (512, 480), cell_size_m=0.1524, camera_height_m=3.048)
    assert nadir is not None, "no pose found"
    error = math.dist(nadir, eye[:2])
    assert error < 0.05, f"tilt {tilt_deg}: nadir {nadir}, camera above {eye[:2]}"
