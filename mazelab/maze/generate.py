"""A seeded random maze generator that only produces solvable mazes."""

from __future__ import annotations

import dataclasses

import numpy as np

from mazelab.directions import Cell
from mazelab.errors import MazeError
from mazelab.maze.model import DEFAULT_CELL_SIZE_M, Maze, Obstacle, Surface


def random_maze(
    rows: int,
    cols: int,
    n_obstacles: int,
    rng: np.random.Generator,
    *,
    start: Cell | None = None,
    goal: Cell | None = None,
    rough_fraction: float = 0.0,
    cell_size_m: float = DEFAULT_CELL_SIZE_M,
    name: str = "",
) -> Maze:
    """A rows × cols maze with exactly n_obstacles cubes and the goal reachable from the start.

    Start defaults to the south-west corner and the goal to the north-east corner. Obstacles
    are tried in a random order and kept only when the goal stays reachable, so the result
    is always solvable; asking for more obstacles than that allows raises MazeError.
    """
    start = (rows - 1, 0) if start is None else start
    goal = (0, cols - 1) if goal is None else goal
    if not 0.0 <= rough_fraction <= 1.0:
        raise MazeError("rough_fraction", f"{rough_fraction}", allowed="0.0 to 1.0")
    base = Maze(rows, cols, start, (goal,), (), cell_size_m, name)
    candidates = [(r, c) for r in range(rows) for c in range(cols) if (r, c) not in (start, goal)]
    order = rng.permutation(len(candidates))
    blocked: set[Cell] = set()
    for index in order:
        if len(blocked) == n_obstacles:
            break
        cell = candidates[int(index)]
        blocked.add(cell)
        if not _connected(rows, cols, start, goal, blocked):
            blocked.discard(cell)
    if len(blocked) < n_obstacles:
        raise MazeError(
            "n_obstacles",
            f"only {len(blocked)} obstacles fit a solvable {rows}x{cols} maze",
            allowed=f"at most {len(blocked)}",
        )
    cells = sorted(blocked)
    rough = rng.random(len(cells)) < rough_fraction
    surfaces: list[Surface] = ["rough" if is_rough else "smooth" for is_rough in rough]
    return base.replace_obstacles(Obstacle(c, s) for c, s in zip(cells, surfaces, strict=True))


def _connected(rows: int, cols: int, start: Cell, goal: Cell, blocked: set[Cell]) -> bool:
    seen = {start}
    stack = [start]
    while stack:
        r, c = stack.pop()
        if (r, c) == goal:
            return True
        for nr, nc in ((r - 1, c), (r, c + 1), (r + 1, c), (r, c - 1)):
            nxt = (nr, nc)
            if 0 <= nr < rows and 0 <= nc < cols and nxt not in blocked and nxt not in seen:
                seen.add(nxt)
                stack.append(nxt)
    return False


def move_obstacles(maze: Maze, k: int, rng: np.random.Generator, name: str = "") -> Maze:
    """A copy of `maze` with `k` of its obstacles moved to free cells (not the start or a
    goal), the goal still reachable: the same size, another layout."""
    if not 0 <= k <= len(maze.obstacles):
        raise MazeError("moved", f"{k}", allowed=f"0 to {len(maze.obstacles)} obstacles")
    goals = set(maze.goals)
    for _ in range(1000):
        keep = list(maze.obstacles)
        moving = sorted(int(i) for i in rng.choice(len(keep), size=k, replace=False))
        moved = [keep[i] for i in moving]
        kept = [o for i, o in enumerate(keep) if i not in moving]
        taken = {o.cell for o in maze.obstacles}
        free = [
            (r, c)
            for r in range(maze.rows)
            for c in range(maze.cols)
            if (r, c) not in taken and (r, c) != maze.start and (r, c) not in goals
        ]
        cells = [free[int(i)] for i in rng.choice(len(free), size=k, replace=False)]
        obstacles = kept + [Obstacle(c, o.surface) for c, o in zip(cells, moved, strict=True)]
        blocked = {o.cell for o in obstacles}
        if all(_connected(maze.rows, maze.cols, maze.start, g, blocked) for g in goals):
            out = maze.replace_obstacles(sorted(obstacles, key=lambda o: o.cell))
            return out if not name else dataclasses.replace(out, name=name)
    raise MazeError("moved", f"no solvable layout with {k} obstacles moved after 1000 draws")
