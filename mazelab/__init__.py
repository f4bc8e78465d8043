"""mazelab: a digital twin of a maze-learning robot and the host loop that drives it."""

from __future__ import annotations

from mazelab.directions import Cell, Direction
from mazelab.envs import register_envs
from mazelab.errors import ConfigError, LinkDown, MazeError, MazelabError
from mazelab.maze.io import load_maze
from mazelab.maze.model import Maze, Obstacle

__all__ = [
    "Cell",
    "ConfigError",
    "Direction",
    "LinkDown",
    "Maze",
    "MazeError",
    "MazelabError",
    "Obstacle",
    "load_maze",
]
__version__ = "0.30.0"

register_envs()
