"""BFS distances and shortest paths against an independent value-iteration oracle."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from mazelab.directions import Direction
from mazelab.envs.grid import GridEnv
from mazelab.maze.generate import random_maze
from mazelab.maze.graph import (
    UNREACHABLE,
    blocked_flags,
    descend,
    distance_field,
    move,
    shortest_path,
)
from mazelab.maze.io import bundled_maze_names, load_maze
from mazelab.maze.model import Maze


def steps_to_goal_by_value_iteration(env: GridEnv) -> np.ndarray:
    """Oracle: Bellman iteration on the env's transition table, cost 1 per move."""
    n = env.maze.n_cells
    goals = {env.maze.state(g) for g in env.maze.goals}
    cost = np.full(n, np.inf)
    for g in goals:
        cost[g] = 0.0
    for _ in range(n):
        new = cost.copy()
        for s in range(n):
            if s in goals or not env.maze.is_free(env.maze.cell(s)):
                continue
            new[s] = min(1.0 + cost[env.P[s][a][0][1]] for a in range(4))
        if np.array_equal(new, cost):
            break
        cost = new
    return cost


@pytest.mark.parametrize("name", bundled_maze_names())
def test_bfs_matches_value_iteration(name: str) -> None:
    maze = load_maze(name)
    dist = distance_field(maze).ravel()
    oracle = steps_to_goal_by_value_iteration(GridEnv(maze))
    for s in range(maze.n_cells):
        if not maze.is_free(maze.cell(s)):
            continue
        expected = UNREACHABLE if np.isinf(oracle[s]) else int(oracle[s])
        assert dist[s] == expected, f"{name}: cell {maze.cell(s)} BFS {dist[s]} != VI {expected}"


def test_bfs_matches_value_iteration_on_random_mazes() -> None:
    for seed in range(10):
        maze = random_maze(9, 11, 30, np.random.default_rng(seed))
        dist = distance_field(maze)
        oracle = steps_to_goal_by_value_iteration(GridEnv(maze))
        assert dist[maze.start] == oracle[maze.state(maze.start)], f"seed {seed}"


@pytest.mark.parametrize("name", bundled_maze_names())
def test_shortest_path_is_a_valid_walk_of_bfs_length(name: str) -> None:
    maze = load_maze(name)
    path = shortest_path(maze)
    assert path[0] == maze.start
    assert path[-1] in maze.goal_cells
    for a, b in itertools.pairwise(path):
        assert move(maze, a, Direction.between(a, b)) == (b, False), f"illegal step {a}->{b}"
    assert len(path) - 1 == distance_field(maze)[maze.start]


def test_move_bumps_walls_and_obstacles() -> None:
    maze = Maze(2, 2, (0, 0), ((1, 1),), ())
    assert move(maze, (0, 0), Direction.N) == ((0, 0), True)
    assert move(maze, (0, 0), Direction.E) == ((0, 1), False)
    assert blocked_flags(maze, (0, 0)) == (True, False, False, True)


def test_descend_follows_the_distance_field_to_the_target() -> None:
    maze = load_maze("lab-15x15")
    dist = distance_field(maze, targets=[maze.start])
    cell = maze.goals[0]
    steps = 0
    while (direction := descend(dist, cell)) is not None:
        cell, bumped = move(maze, cell, direction)
        assert not bumped
        steps += 1
    assert cell == maze.start
    assert steps == dist[maze.goals[0]]
