"""Recentring: a robot the camera sees off its cell's centre drives out to a neighbour and
back across the tape on that axis, which resets the firmware's position along it."""

from __future__ import annotations

from typing import TYPE_CHECKING

from mazelab.directions import Cell, Direction
from mazelab.interface.records import RecordKind
from mazelab.link.results import Readings

if TYPE_CHECKING:
    from mazelab.interface.correction import Corrector

RECENTRE_CELLS = 0.07  # 0.42 in of a 6-in cell: beyond this the robot drives out and back


def recentre(corrector: Corrector, cell: Cell) -> None:
    """Out to a neighbour and back across the tape (`Corrector.out_and_back`), for each axis
    on which the robot stands off `cell`'s centre by more than RECENTRE_CELLS (each a
    `recentre_needed` record): crossing the tape resets the firmware's position along the
    axis it drives. It leaves on the side away from the offset where it can (toward it, the
    line sensors may be past the tape already: the drive overshoots a cell). With no
    known-free way on an axis, a way the IR sees free will do (the record's `ir_way`, None
    if none). Each axis's offset is read from the latest look."""
    st = corrector.state
    for axis, (east_or_south, west_or_north) in enumerate(
        ((Direction.E, Direction.W), (Direction.S, Direction.N))
    ):
        off = corrector.sight.offset_in_cell()[axis]
        if abs(off) < RECENTRE_CELLS:
            continue
        away, toward = (west_or_north, east_or_south) if off > 0 else (east_or_south, west_or_north)
        needed = {"kind": RecordKind.RECENTRE_NEEDED, "cell": list(cell), "offset": round(off, 3)}
        out = next((d for d in (away, toward) if d.step(cell) in st.known_free), None)
        if out is None:  # no cell on this axis seen: the IR, asked, may see a way
            free = ir_free(corrector, cell)
            out = next((d for d in (away, toward) if d in free), None)
            needed["ir_way"] = None if out is None else out.name
        corrector.record(needed)
        if out is None:
            continue
        st.recentres += 1
        corrector.out_and_back(cell, out)
        corrector.bring_to(cell, recentre=False)


def ir_free(corrector: Corrector, cell: Cell) -> set[Direction]:
    """The ways out of `cell` onto the maze that the IR, asked now, sees free (a SENSE)."""
    readings: Readings = corrector.timed("sense", corrector.client.sense)
    blocked = readings.blocked(corrector.state.heading_offset)
    on_maze = corrector.in_bounds or (lambda _: True)
    return {d for d in Direction if not blocked[d] and on_maze(d.step(cell))}
