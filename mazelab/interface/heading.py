"""Which way the robot faces: from a move the camera saw go astray, or from its IR readings
against what the camera has shown of the cells around it (a robot that refuses a move toward
a cell it has been seen in, with a heading belief off by quarter turns no move gave away);
`HeadingBelief` keeps the loop's belief by them."""

from __future__ import annotations

from collections.abc import Callable, Container
from typing import TYPE_CHECKING, Any

from mazelab.directions import Cell, Direction
from mazelab.interface.records import RecordKind
from mazelab.link.results import Readings

if TYPE_CHECKING:
    from mazelab.interface.sight import Sight
    from mazelab.interface.state import LoopState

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


class HeadingBelief:
    """Keeps the loop's heading offset (`LoopState.heading_offset`, passed on each call: a
    resume puts a new state in the loop) true to what the camera and the IR show. Each
    change is counted, and returned as its `heading` record for the step log. Without
    `in_bounds` a refusal's readings are not matched against the map."""

    def __init__(self, in_bounds: Callable[[Cell], bool] | None) -> None:
        self.in_bounds = in_bounds

    def after_look(self, st: LoopState, seen: Cell | None, sight: Sight) -> dict[str, Any] | None:
        """If the last MOVED (`st.pending_move`) went another way than asked, by the cell
        `seen` now, the belief is off by that many quarter turns (unless the robot now stands
        far from a centre: not a clean one-cell move, no evidence)."""
        if st.pending_move is None or seen is None:
            return None
        start, asked, offset = st.pending_move
        st.pending_move = None
        if not sight.near_centre(0.25):
            return None
        went = astray_offset(start, asked, seen, offset, st.heading_offset)
        return self.take(st, went, "moved astray")

    def after_refusal(self, st: LoopState, cell: Cell, readings: Readings) -> dict[str, Any] | None:
        """A move from `cell` toward a cell the robot has stood in was refused: if its IR
        `readings` do not fit the known cells around in the heading believed, take the
        nearest that fits (a wrong pick shows at the next move, astray or refused)."""
        if self.in_bounds is None:
            return None
        fit = refitted_offset(readings, cell, st.known_free, self.in_bounds, st.heading_offset)
        return self.take(st, fit, "IR against the map")

    @staticmethod
    def take(st: LoopState, offset: int | None, reason: str) -> dict[str, Any] | None:
        """Take a new heading offset (None: keep the belief), counted: its record."""
        if offset is None:
            return None
        st.heading_offset = offset
        st.heading_fixes += 1
        return {"kind": RecordKind.HEADING, "reason": reason, "offset": offset}
