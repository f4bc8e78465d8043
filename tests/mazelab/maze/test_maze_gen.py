"""The seeded random maze generator."""

from __future__ import annotations

import numpy as np
import pytest

from mazelab.errors import MazeError
from mazelab.maze.generate import random_maze
from mazelab.maze.graph import distance_field


def test_same_seed_same_maze() -> None:
    a = random_maze(15, 15, 28, np.random.default_rng(7), rough_fraction=0.5)
    b = random_maze(15, 15, 28, np.random.default_rng(7), rough_fraction=0.5)
    assert a == b


def test_different_seeds_differ() -> None:
    mazes = {random_maze(15, 15, 28, np.random.default_rng(s)).obstacle_cells for s in range(5)}
    assert len(mazes) == 5


@pytest.mark.parametrize("seed", range(20))
def test_always_solvable_with_the_requested_obstacles(seed: int) -> None:
    maze = random_maze(8, 8, 24, np.random.default_rng(seed))
    assert len(maze.obstacles) == 24
    assert distance_field(maze)[maze.start] > 0


def test_rough_fraction_sets_surfaces() -> None:
    maze = random_maze(10, 10, 30, np.random.default_rng(1), rough_fraction=1.0)
    assert {o.surface for o in maze.obstacles} == {"rough"}


def test_too_many_obstacles_is_a_clear_error() -> None:
    with pytest.raises(MazeError, match=r"field 'n_obstacles': only \d+ obstacles fit"):
        random_maze(3, 3, 8, np.random.default_rng(0))
