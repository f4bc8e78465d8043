"""Routes over the cells the camera has seen the robot in: BFS first steps and distance fields."""

from __future__ import annotations

from collections import deque
from collections.abc import Set

import numpy as np

from mazelab.directions import Cell, Direction

Edge = tuple[Cell, Direction]


def first_step(
    start: Cell, target: Cell, free: Set[Cell], avoid: Set[Edge] = frozenset()
) -> Direction:
    """First move of a shortest route from `start` to `target` over `free` cells (and the
    target) that uses no `avoid` edge; with no such route (the robot is where the camera has
    not seen it before: after a crash, say) a step toward the target not yet refused, else to
    a free neighbour. Stepping to a free neighbour first would send it back and forth between
    two cells it knows."""
    allowed = set(free) | {target}
    previous: dict[Cell, Edge] = {}
    queue = deque([start])
    seen = {start}
    while queue:
        cell = queue.popleft()
        if cell == target:
            while previous[cell][0] != start:
                cell = previous[cell][0]
            return previous[cell][1]
        for d in Direction:
            nxt = d.step(cell)
            if nxt in allowed and nxt not in seen and (cell, d) not in avoid:
                seen.add(nxt)
                previous[nxt] = (cell, d)
                queue.append(nxt)
    toward = _toward(start, target)
    for d in toward:
        if (start, d) not in avoid:
            return d
    for d in Direction:
        if d.step(start) in free and (start, d) not in avoid:
            return d
    return toward[0] if toward else Direction.N


def _toward(start: Cell, target: Cell) -> list[Direction]:
    """The moves that bring `start` closer to `target`, the larger gap first."""
    dr, dc = target[0] - start[0], target[1] - start[1]
    vertical = [Direction.S if dr > 0 else Direction.N] if dr else []
    horizontal = [Direction.E if dc > 0 else Direction.W] if dc else []
    return vertical + horizontal if abs(dr) >= abs(dc) else horizontal + vertical


def distance_over(cells: Set[Cell], target: Cell, shape: tuple[int, int]) -> np.ndarray:
    """BFS distances to `target` walking only on `cells`; −1 elsewhere."""
    found = {target: 0}
    queue = deque([target])
    while queue:
        cell = queue.popleft()
        here = found[cell] + 1
        row, col = cell
        for nxt in ((row - 1, col), (row, col + 1), (row + 1, col), (row, col - 1)):
            if nxt in cells and nxt not in found:
                found[nxt] = here
                queue.append(nxt)
    dist = np.full(shape, -1, dtype=np.int64)
    rows, cols = shape
    for (row, col), steps in found.items():
        if 0 <= row < rows and 0 <= col < cols:
            dist[row, col] = steps
    return dist
