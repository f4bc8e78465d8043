"""The maze: a frozen grid model, its YAML form, graph functions and a seeded generator.

Owns what a maze *is* (cells, start, goals, surfaced obstacles, cell size in metres), how it is
read and written (`io`: YAML files, in the explicit form or a text map, `map_notation`; errors
name the file, line and field, and `maze_problems` lists them all), what can be computed from
it alone (`graph`: moves, BFS distance fields, shortest paths, descent on a field) and random
solvable mazes (`generate`). Imports numpy, yaml and `mazelab.directions`/`mazelab.errors`
only: everything else builds on it.
"""

from __future__ import annotations

from mazelab.maze.generate import random_maze
from mazelab.maze.graph import distance_field, shortest_path, shortest_path_length
from mazelab.maze.io import (
    bundled_maze_names,
    load_maze,
    maze_from_yaml,
    maze_problems,
    save_maze,
)
from mazelab.maze.model import Maze, Obstacle, Surface

__all__ = [
    "Maze",
    "Obstacle",
    "Surface",
    "bundled_maze_names",
    "distance_field",
    "load_maze",
    "maze_from_yaml",
    "maze_problems",
    "random_maze",
    "save_maze",
    "shortest_path",
    "shortest_path_length",
]
