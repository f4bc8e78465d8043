"""The maze without the robot, in a client of its own, for the IR's rays.

A `rayTestBatch` of the IR's 36 rays took 290–360 µs in the physics client and 93 µs in a
copy of the static maze alone, with the same hit fractions and normals: rays cast near the
robot's multibody cost three times as much, even with the robot masked out of the test. The
robot's own body never blocks its rays (they start outside its skin), and the maze does not
move, so the copy needs no stepping and no saving with the physics.
"""

from __future__ import annotations

from mazelab.maze.model import Maze
from twin._pybullet import BulletClient
from twin.scene import Scene, build_scene


class RayScene:
    """The static maze (floor, borders, cubes with their surfaces) in a DIRECT client."""

    def __init__(self, maze: Maze) -> None:
        self.physics = BulletClient()
        self.scene: Scene = build_scene(self.physics, maze)

    def close(self) -> None:
        """Disconnect the client."""
        self.physics.close()
