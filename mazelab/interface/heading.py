"""Which way the robot faces: from a move the camera saw go astray, or from its IR readings
against what the camera has shown of the cells around it (a robot that refuses a move toward
a cell it has been seen in, with a heading belief off by quarter turns no move gave away)."""

from __future__ import annotations

from collections.abc import Callable, Container

from mazelab.directions import Cell, Direction
from mazelab.link.results import Readings

CLEAN_START_CELLS = 0.2  # a start this near the tape a move crossed gives no evidence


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


def refitted_offset(
    readings: Readings,
    cell: Cell,
    free: Container[Cell],
    in_bounds: Callable[[Cell], bool],
    believed: int,
) -> int | None:
    """The heading offset to take after a refusal toward a cell in `free`: None while the
    `believed` one fits (or none does), else the nearest that fits (a quarter either way
    first)."""
    fitting = offsets_that_fit(readings, cell, free, in_bounds)
    if not fitting or believed in fitting:
        return None
    nearest = (believed + 1) % 4, (believed + 3) % 4
    return next((o for o in nearest if o in fitting), fitting[0])


def astray_offset(
    start: Cell, asked: int, seen: Cell, start_offset: tuple[float, float], believed: int
) -> int | None:
    """The heading offset a move `asked` (a direction on the floor) from `start` shows when
    the camera then sees the robot in the neighbour `seen`; None if it went as asked, if
    `seen` is no neighbour, or if the robot stood within the reach of a drive's drift of
    the tape it crossed (`start_offset`, cells east and south of the start's centre)."""
    dx, dy = start_offset
    for went in Direction:
        toward = dx * went.delta[1] + dy * went.delta[0]
        if went.step(start) == seen and int(went) != asked and toward <= CLEAN_START_CELLS:
            return (believed + int(went) - asked) % 4
    return None
