"""The exploration floor: expected steps of ε-greedy on the true Q* under an ε schedule."""

from __future__ import annotations

import numpy as np

from mazelab.directions import Direction
from mazelab.maze.graph import UNREACHABLE, distance_field, move
from mazelab.maze.model import Maze


def expected_steps_to_goal(maze: Maze, epsilon: float) -> float:
    """Expected moves from the start to a goal of ε-greedy on Q* (ties uniform).

    With probability ε a uniform random action (walls included), else a uniform choice
    among the optimal actions, those that lower the BFS distance. Solves (I − P) h = 1 over
    the non-goal reachable cells.
    """
    dist = distance_field(maze)
    cells = [
        (r, c)
        for r in range(maze.rows)
        for c in range(maze.cols)
        if dist[r, c] > 0 and maze.is_free((r, c))
    ]
    index = {cell: i for i, cell in enumerate(cells)}
    n = len(cells)
    transition = np.zeros((n, n))
    for cell, i in index.items():
        outcomes = [move(maze, cell, d)[0] for d in Direction]
        optimal = [nxt for nxt in outcomes if dist[nxt] == dist[cell] - 1]
        for nxt in outcomes:
            p = epsilon / len(Direction) + ((1 - epsilon) / len(optimal) if nxt in optimal else 0.0)
            if nxt in index:
                transition[i, index[nxt]] += p
    if dist[maze.start] == UNREACHABLE:
        raise ValueError("the goal is unreachable")
    hitting = np.linalg.solve(np.eye(n) - transition, np.ones(n))
    return float(hitting[index[maze.start]])


def exploration_floor(maze: Maze, epsilons: list[float]) -> float:
    """Total expected steps of ε-greedy on Q* over trials run at the given ε values."""
    cache: dict[float, float] = {}
    total = 0.0
    for eps in epsilons:
        if eps not in cache:
            cache[eps] = expected_steps_to_goal(maze, eps)
        total += cache[eps]
    return total
