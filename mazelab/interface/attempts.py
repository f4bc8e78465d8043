"""What one correction (`Corrector.bring_to`) has tried: the moves the robot refused, and the
back-outs that left it as far past its cell's tape as before.

A robot whose heading belief is a quarter turn off drives a back-out and its way back across
the other axis: it comes back where it was, as far off its centre, and the camera, seeing it
in the cell it left, finds nothing astray. Backing out again does the same; two such tries
give way to the move itself, which shows the heading: the camera sees it go astray, or the
robot refuses it and its IR is matched against the map."""

from __future__ import annotations

from dataclasses import dataclass, field

from mazelab.interface.routes import Edge

TRIES_PER_EDGE = 2  # a move refused, or a back-out futile, this often is not tried again
FUTILE_GAIN_CELLS = 0.03  # a back-out that brought the robot less than this nearer: futile


@dataclass
class Attempts:
    """Counts per edge (the cell the robot was seen in, the way it was sent) of one
    correction's refusals and futile back-outs, and the back-out whose effect the next look
    shows (the edge, and how far past its tape the robot stood before it [cells])."""

    refused: dict[Edge, int] = field(default_factory=dict)
    futile: dict[Edge, int] = field(default_factory=dict)
    backed_out: tuple[Edge, float] | None = None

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
