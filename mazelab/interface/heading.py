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
    fitting = []
    for offset in range(4):
        blocked = readings.blocked(offset)
        if all(
            blocked[d] if not in_bounds(d.step(cell)) else not (blocked[d] and d.step(cell) in free)
            for d in Direction
        ):
            fitting.append(offset)
    return fitting
