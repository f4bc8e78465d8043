"""The touch sensor's shortcut: the clearance map against a brute-force distance, and the
shortcut against the contacts PyBullet reports."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mazelab.directions import Direction
from mazelab.maze.generate import random_maze
from mazelab.maze.io import load_maze
from mazelab.maze.model import Maze
from twin.scene import BORDER_THICKNESS_M
from twin.sensors.clearance import ObstacleClearance
from twin.world import CONTACT_SLACK_M, TwinConfig, TwinWorld


def solid_boxes(maze: Maze) -> list[tuple[float, float, float, float]]:
    """(x0, x1, y0, y1) [m] of every cube and of the four borders, as the scene builds them."""
    half_w, half_h, size = maze.width_m / 2, maze.height_m / 2, maze.cell_size_m
    boxes = []
    for obstacle in maze.obstacles:
        x, y = maze.cell_centre_m(obstacle.cell)
        boxes.append((x - size / 2, x + size / 2, y - size / 2, y + size / 2))
    t = BORDER_THICKNESS_M
    boxes += [
        (-half_w - t, half_w + t, half_h, half_h + t),
        (-half_w - t, half_w + t, -half_h - t, -half_h),
        (half_w, half_w + t, -half_h, half_h),
        (-half_w - t, -half_w, -half_h, half_h),
    ]
    return boxes


def nearest_solid_m(boxes: list[tuple[float, float, float, float]], x: float, y: float) -> float:
    """The distance [m] from (x, y) to the nearest box (0 inside one)."""
    return min(
        math.hypot(max(x0 - x, 0.0, x - x1), max(y0 - y, 0.0, y - y1)) for x0, x1, y0, y1 in boxes
    )


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("clearance_m", [0.02, 0.0744 + CONTACT_SLACK_M, 0.14])
def test_clearance_agrees_with_the_distance_to_every_cube_and_border(
    seed: int, clearance_m: float
) -> None:
    rng = np.random.default_rng(seed)
    maze = random_maze(7, 9, 18, rng)
    clearance, boxes = ObstacleClearance(maze, clearance_m), solid_boxes(maze)
    clear_seen = 0
    for x, y in rng.uniform(
        (-maze.width_m / 2, -maze.height_m / 2), (maze.width_m / 2, maze.height_m / 2), (4000, 2)
    ):
        distance = nearest_solid_m(boxes, x, y)
        if clearance.is_clear(x, y):
            clear_seen += 1
            assert distance >= clearance_m - 1e-12, (
                f"({x:.4f}, {y:.4f}) called clear, {distance:.4f} m from a solid "
                f"(clearance {clearance_m} m)"
            )
        else:
            assert distance < clearance_m + 1e-9, (
                f"({x:.4f}, {y:.4f}) called blocked, {distance:.4f} m from every solid "
                f"(clearance {clearance_m} m)"
            )
    assert clear_seen > 0, "no point of a 7x9 maze with 18 cubes was clear: nothing was tested"


def test_a_clearance_of_a_cell_or_more_is_refused() -> None:
    maze = load_maze("lab-6x6-6")
    with pytest.raises(ValueError, match="clearance"):
        ObstacleClearance(maze, maze.cell_size_m)


def test_a_twin_with_cells_narrower_than_the_bumper_reach_asks_for_every_contact() -> None:
    maze = random_maze(4, 4, 0, np.random.default_rng(0), cell_size_m=0.09)
    world = TwinWorld(maze, TwinConfig(seed=0))
    try:
        assert world.touch.clearance is None, "a clearance map on 0.09-m cells (reach 0.104 m)"
        assert not world.read_line_and_touch()[1], "the bumper closed at rest on the start cell"
    finally:
        world.close()


@pytest.mark.slow
def test_the_shortcut_never_hides_a_contact() -> None:
    """Drive the robot into cubes and borders from many poses: wherever PyBullet reports a
    contact on the bumper, the map must not call the centre clear, and the touch read with
    the centre must equal the read that asks for the contacts."""
    maze = load_maze("lab-15x15")
    world = TwinWorld(maze, TwinConfig(seed=0))
    touch, rng = world.touch, np.random.default_rng(4)
    assert touch.clearance is not None, "the twin's touch sensor has no clearance map"
    free = [(r, c) for r in range(maze.rows) for c in range(maze.cols) if maze.is_free((r, c))]
    contacts = closed = clear = 0
    for _ in range(250):
        cell = free[int(rng.integers(len(free)))]
        world.place_robot(cell, Direction(int(rng.integers(4))), tuple(rng.uniform(-0.03, 0.03, 2)),
                          float(rng.uniform(-0.8, 0.8)))  # fmt: skip
        world.robot.set_commands(*rng.uniform(0.2, 1.0, 2))
        for _ in range(40):
            world.step()
            x, y, _ = world.true_pose()
            touching = any(
                c[2] != touch.floor_id
                for c in world.physics.getContactPoints(
                    bodyA=touch.robot_id, linkIndexA=touch.bumper_link
                )
            )
            is_clear = touch.clearance.is_clear(x, y)
            assert not (touching and is_clear), f"a contact at ({x:.4f}, {y:.4f}), called clear"
            assert touch.read((x, y)) == touch.read(), f"the shortcut changed a read at {x, y}"
            contacts += touching
            closed += touch.read()
            clear += is_clear
    world.close()
    assert contacts > 100, f"too few contacts to test ({contacts} ticks)"
    assert closed > 20, f"the bumper closed too rarely to test ({closed} ticks)"
    assert clear > 1000, f"the shortcut was hardly taken ({clear} ticks)"
