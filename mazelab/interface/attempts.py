"""What one correction (`Corrector.bring_to`) has tried: the moves the robot refused, and the
back-outs that left it as far past its cell's tape as before.

Routes go round an edge refused twice. Where every route uses one (a one-cell corridor),
the robot steps aside to a known-free neighbour, and the refusals are then forgotten: from
there it comes back and tries them again, now squared and recentred by the two moves,
instead of stepping back and forth until its corrections run out.

A robot whose heading belief is a quarter turn off drives a back-out and its way back across
the other axis: it comes back where it was, as far off its centre, and the camera, seeing it
in the cell it left, finds nothing astray. Backing out again does the same; two such tries
give way to the move itself, which shows the heading: the camera sees it go astray, or the
robot refuses it and its IR is matched against the map.

A robot wedged on a cube's corner, its line sensors already over the tape ahead, answers
MOVED and stays where it was: the look after such a move, seeing it in the cell it left,
counts the move as refused."""

from __future__ import annotations

from collections.abc import Set
from dataclasses import dataclass, field

from mazelab.directions import Cell, Direction
from mazelab.interface.routes import Edge, first_step, route_step
from mazelab.link.results import Readings

TRIES_PER_EDGE = 2  # a move refused, or a back-out futile, this often is not tried again
FUTILE_GAIN_CELLS = 0.03  # a back-out that brought the robot less than this nearer: futile


@dataclass
class Attempts:
    """Counts per edge (the cell the robot was seen in, the way it was sent) of one
    correction's refusals and futile back-outs, the back-out whose effect the next look
    shows (the edge, and how far past its tape the robot stood before it [cells]), and
    whether the last step was a step aside (every route used a refused edge), and the move
    answered MOVED whose effect the next look shows (its edge, the readings it answered
    with, and the loop's refusals in a row and ALIGNs since a move before it)."""

    refused: dict[Edge, int] = field(default_factory=dict)
    futile: dict[Edge, int] = field(default_factory=dict)
    backed_out: tuple[Edge, float] | None = None
    stepped_aside: bool = False
    moved: tuple[Edge, Readings, int, int] | None = None

    def first_step(self, start: Cell, target: Cell, free: Set[Cell]) -> Direction:
        """The next correction's move from `start` toward `target` over `free` cells, round
        the edges refused twice (`routes.first_step`). After a step aside the refusals are
        forgotten first, so that the robot comes back and tries them again."""
        if self.stepped_aside:
            self.refused.clear()
            self.stepped_aside = False
        avoid = self.avoid()
        self.stepped_aside = bool(avoid) and (
            route_step(start, target, free, avoid) is None
            and route_step(start, target, free) is not None
        )
        return first_step(start, target, free, avoid)

    def avoid(self) -> set[Edge]:
        """The edges refused TRIES_PER_EDGE times: routes go round them."""
        return {edge for edge, n in self.refused.items() if n >= TRIES_PER_EDGE}

    def refuse(self, edge: Edge) -> int:
        """Count a refusal along `edge`; how many there have been."""
        self.refused[edge] = self.refused.get(edge, 0) + 1
        return self.refused[edge]

    def backed_out_along(self, edge: Edge, went: bool, past_cells: float) -> None:
        """Note a back-out along `edge` from `past_cells` past the tape: a refusal if the
        robot did not go, else one for the next look to judge."""
        if went:
            self.backed_out = (edge, past_cells)
        else:
            self.refuse(edge)

    def judge_back_out(self, edge: Edge, past_cells: float) -> None:
        """Judge the last back-out by the look after it, the robot now `past_cells` past the
        tape on the far side of `edge`: along the same edge and less than
        FUTILE_GAIN_CELLS nearer its centre, it was futile."""
        if self.backed_out is not None:
            last, before = self.backed_out
            self.backed_out = None
            if last == edge and past_cells > before - FUTILE_GAIN_CELLS:
                self.futile[edge] = self.futile.get(edge, 0) + 1

    def worth_backing_out(self, edge: Edge) -> bool:
        """Whether a back-out along `edge` may still help: not after TRIES_PER_EDGE
        refusals of it, nor after as many futile ones."""
        return (
            self.refused.get(edge, 0) < TRIES_PER_EDGE and self.futile.get(edge, 0) < TRIES_PER_EDGE
        )

    def judge_move(self, seen: Cell | None) -> tuple[Edge, Readings, int, int] | None:
        """Judge the last move answered MOVED by the look after it, the robot now seen in
        `seen`: still in the cell it left, it went nowhere, a refusal of its edge (returned,
        with what `moved` holds); else None."""
        last, self.moved = self.moved, None
        if last is None or seen != last[0][0]:
            return None
        self.refuse(last[0])
        return last
