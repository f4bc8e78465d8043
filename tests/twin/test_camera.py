"""The overhead camera: composited frames equal full renders; the disc is where it should be."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from mazelab.directions import Direction
from mazelab.maze.io import load_maze
from mazelab.maze.model import INCH_M
from mazelab.vision.camera_profile import CameraProfile
from twin.world import TwinConfig, TwinWorld


@pytest.fixture(scope="module")
def quiet_world():  # type: ignore[no-untyped-def]
    world = TwinWorld(load_maze("lab-15x15"), TwinConfig(seed=0, noise_scale=0.0))
    yield world
    world.close()


def _window(world: TwinWorld) -> tuple[int, int, int, int]:
    x, y, _ = world.true_pose()
    return world.camera.robot_window(
        x, y, world.params.body_radius_m + 0.006, world.params.height_m
    )


def bench_poses(
    frames: int, seed: int = 1
) -> list[tuple[tuple[int, int], Direction, tuple[float, float]]]:
    """Random free cells, headings and offsets of up to an inch, drawn as bench.twin draws them."""
    maze = load_maze("lab-15x15")
    rng = np.random.default_rng(seed)
    cells = [(int(rng.integers(15)), int(rng.integers(15))) for _ in range(frames)]
    poses = []
    for cell in (c for c in cells if maze.is_free(c)):
        heading = Direction(int(rng.integers(4)))
        dx, dy = rng.uniform(-1, 1, 2) * INCH_M
        poses.append((cell, heading, (float(dx), float(dy))))
    return poses


POSES = bench_poses(20) + bench_poses(20, seed=2)


@pytest.mark.parametrize(("cell", "heading", "offset"), POSES, ids=str)
def test_composited_frame_equals_a_full_render(
    quiet_world: TwinWorld, cell: tuple[int, int], heading: Direction, offset: tuple[float, float]
) -> None:
    """The window re-rendered with an off-axis projection matches the full render: a pixel on
    a triangle edge may flip, and now and then the disc's shading is one gray level off."""
    quiet_world.place_robot(cell, heading, offset_m=offset)
    composite = quiet_world.camera.clean_frame(_window(quiet_world)).astype(int)
    full = quiet_world.camera.render_full().astype(int)
    off = np.abs(composite - full)
    flipped = int(np.count_nonzero(off > 2))
    assert flipped <= 2, f"{flipped} pixels differ by more than 2 gray levels from the full render"
    assert float(off.mean()) < 0.001, f"mean difference {off.mean():.4f} gray levels"


def test_frame_is_8_bit_gray_at_the_configured_size(quiet_world: TwinWorld) -> None:
    frame = quiet_world.camera_frame()
    assert frame.shape == (480, 512)
    assert frame.dtype == np.uint8


@pytest.mark.parametrize("cell", [(14, 0), (7, 7), (1, 13)])
def test_disc_appears_where_the_projection_of_the_true_pose_says(
    quiet_world: TwinWorld, cell: tuple[int, int]
) -> None:
    quiet_world.place_robot(cell, Direction.N, offset_m=(0.5 * INCH_M, 0.2 * INCH_M))
    x, y, _ = quiet_world.true_pose()
    ((u, v),) = quiet_world.camera.project(np.array([[x, y, quiet_world.params.height_m]]))
    frame = quiet_world.camera.clean_frame(_window(quiet_world))
    x0, x1, y0, y1 = _window(quiet_world)
    white = (frame[y0:y1, x0:x1] >= 200).astype(np.uint8)
    # the tape lines are 1-2 px wide: an opening removes them and keeps the disc
    disc = cv2.morphologyEx(white, cv2.MORPH_OPEN, np.ones((5, 5), np.uint8))
    _, labels = cv2.connectedComponents(disc)
    label = labels[int(v) - y0, int(u) - x0]
    assert label > 0, "the projected disc centre is not on a white blob"
    rows, cols = np.nonzero(labels == label)
    assert rows.size > 100, "the white disc should cover many pixels"
    cu, cv = cols.mean() + x0, rows.mean() + y0
    assert abs(cu - u) < 0.5, f"disc centre u {cu:.2f} vs projection {u:.2f}"
    assert abs(cv - v) < 0.5, f"disc centre v {cv:.2f} vs projection {v:.2f}"


def test_noise_changes_frames_but_not_their_mean() -> None:
    world = TwinWorld(load_maze("lab-6x6-6"), TwinConfig(seed=1, noise_scale=1.0))
    try:
        a, b = world.camera_frame(), world.camera_frame()
        clean = world.camera.clean_frame(None)
        assert np.count_nonzero(a != b) > 0.5 * a.size
        assert abs(float(a.astype(float).mean() - clean.astype(float).mean())) < 0.5
    finally:
        world.close()


def test_resolution_is_configurable() -> None:
    small = CameraProfile(width_px=256, height_px=240)
    world = TwinWorld(load_maze("lab-6x6-6"), TwinConfig(camera=small))
    try:
        assert world.camera_frame().shape == (240, 256)
    finally:
        world.close()


def test_projection_matches_where_the_renderer_draws() -> None:
    """A flat white rectangle: the lit pixels are exactly those whose centres project inside."""
    from twin._pybullet import BulletClient, p
    from twin.camera import OverheadCamera

    physics = BulletClient()
    try:
        floor = physics.createVisualShape(
            p.GEOM_BOX, halfExtents=[2, 2, 0.01], rgbaColor=[0, 0, 0, 1]
        )
        physics.createMultiBody(0, -1, floor, basePosition=[0, 0, -0.01])
        square = physics.createVisualShape(
            p.GEOM_BOX, halfExtents=[0.4, 0.3, 0.001], rgbaColor=[1, 1, 1, 1]
        )
        physics.createMultiBody(0, -1, square, basePosition=[-0.1, 0.1, 0.0])
        camera = OverheadCamera(physics, 2.5)
        frame = camera.render_full()
        (u0, v0), (u1, v1) = camera.project(np.array([[-0.5, 0.4, 0.001], [0.3, -0.2, 0.001]]))
        cols = np.nonzero(frame[220] > 128)[0]
        rows = np.nonzero(frame[:, 240] > 128)[0]
        assert (cols.min(), cols.max()) == (int(np.ceil(u0)), int(np.floor(u1)))
        assert (rows.min(), rows.max()) == (int(np.ceil(v0)), int(np.floor(v1)))
    finally:
        physics.close()
