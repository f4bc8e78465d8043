"""Graph functions over a maze: moves, BFS distance fields, shortest paths."""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable

import numpy as np

from mazelab.directions import Cell, Direction
from mazelab.maze.model import Maze

UNREACHABLE = -1


def move(maze: Maze, cell: Cell, direction: Direction) -> tuple[Cell, bool]:
    """The deterministic grid move: (next cell, bumped); a bump leaves the cell unchanged."""
    nxt = direction.step(cell)
    if maze.is_free(nxt):
        return nxt, False
    return cell, True


def blocked_flags(maze: Maze, cell: Cell) -> tuple[bool, bool, bool, bool]:
    """For N, E, S, W: whether a wall or an obstacle blocks that neighbour."""
    n, e, s, w = (not maze.is_free(d.step(cell)) for d in Direction)
    return (n, e, s, w)


def distance_field(maze: Maze, targets: Iterable[Cell] | None = None) -> np.ndarray:
    """BFS steps from every cell to the nearest target (default: the goals); -1 if unreachable."""
    dist = np.full((maze.rows, maze.cols), UNREACHABLE, dtype=np.int64)
    queue: deque[Cell] = deque()
    for cell in maze.goals if targets is None else targets:
        if maze.is_free(cell) and dist[cell] == UNREACHABLE:
            dist[cell] = 0
            queue.append(cell)
    while queue:
        cell = queue.popleft()
        for _, nxt in maze.free_neighbours(cell):
            if dist[nxt] == UNREACHABLE:
                dist[nxt] = dist[cell] + 1
                queue.append(nxt)
    return dist


def shortest_path_length(maze: Maze, start: Cell | None = None) -> int:
    """Number of moves on a shortest path from start (default: the maze's) to a goal."""
    d = int(distance_field(maze)[maze.start if start is None else start])
    if d == UNREACHABLE:
        raise ValueError(f"no goal is reachable from {start}")
    return d


def shortest_path(maze: Maze, start: Cell | None = None) -> list[Cell]:
    """The cells of one shortest path from start to a goal, both ends included.

    Ties between equally short next steps are broken in Direction order, so the path is
    reproducible.
    """
    dist = distance_field(maze)
    cell = maze.start if start is None else start
    if dist[cell] == UNREACHABLE:
        raise ValueError(f"no goal is reachable from {cell}")
    path = [cell]
    while dist[cell] > 0:
        cell = next(n for _, n in maze.free_neighbours(cell) if dist[n] == dist[cell] - 1)
        path.append(cell)
    return path


def descend(dist: np.ndarray, cell: Cell) -> Direction | None:
    """The direction of steepest descent on a distance field, or None at a minimum.

    Cells marked -1 are not entered; ties go to the first direction in N, E, S, W order.
    """
    here = int(dist[cell])
    best: tuple[int, Direction] | None = None
    rows, cols = dist.shape
    for d in Direction:
        r, c = d.step(cell)
        if 0 <= r < rows and 0 <= c < cols and dist[r, c] != UNREACHABLE:
            value = int(dist[r, c])
            if value < here and (best is None or value < best[0]):
                best = (value, d)
    return None if best is None else best[1]
