"""The scene: cubes on their cells, the robot on the start cell, separate clients."""

from __future__ import annotations

import math

from mazelab.directions import Direction
from mazelab.maze.io import load_maze
from mazelab.maze.model import INCH_M
from twin._pybullet import p
from twin.params import load_robot_params
from twin.world import TwinConfig, TwinWorld


def test_cubes_stand_on_their_cells_with_their_surfaces() -> None:
    maze = load_maze("lab-15x15").with_surfaces("rough")
    world = TwinWorld(maze, TwinConfig(seed=0))
    try:
        assert set(world.scene.cube_ids) == maze.obstacle_cells
        for cell, body in world.scene.cube_ids.items():
            (x, y, z), _ = p.getBasePositionAndOrientation(body, physicsClientId=world.client)
            cx, cy = maze.cell_centre_m(cell)
            assert math.hypot(x - cx, y - cy) < 1e-9, f"cube of {cell} is off its cell"
            assert abs(z - 3 * INCH_M) < 1e-9, "a 6-inch cube stands on the floor"
            assert world.scene.surface_of_body[body] == "rough"
            low, high = p.getAABB(body, physicsClientId=world.client)
            assert abs((high[0] - low[0]) - 6 * INCH_M) < 1e-3
    finally:
        world.close()


def test_robot_starts_centred_on_the_start_cell_facing_north() -> None:
    maze = load_maze("lab-15x15")
    world = TwinWorld(maze, TwinConfig(seed=0))
    try:
        x, y, yaw = world.true_pose()
        cx, cy = maze.cell_centre_m(maze.start)
        assert math.hypot(x - cx, y - cy) < 0.1 * INCH_M
        assert abs(math.remainder(yaw - Direction.N.yaw_rad, 2 * math.pi)) < math.radians(1)
        assert world.true_cell() == maze.start
    finally:
        world.close()


def test_robot_dimensions_match_the_paper() -> None:
    params = load_robot_params()
    assert abs(params.body_radius_m * 2 - 4.5 * INCH_M) < 1e-9
    assert abs(params.height_m - 6 * INCH_M) < 1e-9
    world = TwinWorld(load_maze("lab-6x6-6"), TwinConfig(seed=0))
    try:
        low, high = p.getAABB(world.robot.body_id, -1, physicsClientId=world.client)
        assert abs((high[0] - low[0]) - 4.5 * INCH_M) < 0.01, "4.5 in across"
        tops = [
            p.getAABB(world.robot.body_id, link, physicsClientId=world.client)[1][2]
            for link in range(-1, p.getNumJoints(world.robot.body_id, physicsClientId=world.client))
        ]
        assert max(tops) < 6 * INCH_M + 0.005
    finally:
        world.close()


def test_two_twins_in_one_process_are_independent() -> None:
    maze = load_maze("lab-6x6-6")
    a, b = TwinWorld(maze, TwinConfig(seed=1)), TwinWorld(maze, TwinConfig(seed=1))
    try:
        assert a.client != b.client
        a.robot.set_commands(1.0, 1.0)
        for _ in range(50):
            a.step()
        assert a.true_pose() != b.true_pose(), "driving one twin moved the other"
        assert math.hypot(b.true_pose()[0] - maze.cell_centre_m(maze.start)[0], 0) < 0.01
    finally:
        a.close()
        b.close()
