"""Which way the robot faces, from its IR readings and what the camera has shown of the
cells around it: the check for a heading belief off by quarter turns that no move gave away
(a robot that refuses a move toward a cell it has been seen in)."""

from __future__ import annotations

from collections.abc import Callable, Container

from mazelab.directions import Cell, Direction
from mazelab.link.results import Readings


def offsets_that_fit(
    readings: Readings,
    cell: Cell,
    free: Container[Cell],
    in_bounds: Callable[[Cell], bool],
) -> list[int]:
    """The heading offsets (quarter turns clockwise of the heading the robot reports) under
    which its IR readings fit what is known around `cell`: nothing seen toward a cell the
    robot has stood in (`free`), and the maze's border seen on every side it lies."""
    return [offset for offset in range(4) if _fits(readings.blocked(offset), cell, free, in_bounds)]


def _fits(
    blocked: tuple[bool, bool, bool, bool],
    cell: Cell,
    free: Container[Cell],
    in_bounds: Callable[[Cell], bool],
) -> bool:
    """Whether IR flags on the floor (N, E, S, W) fit the known cells around `cell`."""
    for direction in Direction:
        ahead = direction.step(cell)
        if not in_bounds(ahead):
            if not blocked[direction]:  # the border, unseen
                return False
        elif blocked[direction] and ahead in free:  # a cell stood in, seen blocked
            return False
    return True
