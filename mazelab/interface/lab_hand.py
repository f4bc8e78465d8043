"""The lab assistant's hand: lifts the robot onto a cell, square and facing the way its
firmware believes, a limited number of times a run, each lift counted, with a record of why
it was lent. On the twin a simulated hand; on the real robot the person at the terminal
(`mazelab.interface.person`), when the run asks for one."""

from __future__ import annotations

import logging
from collections.abc import Callable
from typing import Any

from mazelab.directions import Cell, Direction
from mazelab.interface.records import RecordKind
from mazelab.interface.sight import Sight
from mazelab.interface.state import LoopState

log = logging.getLogger(__name__)
# lifts the robot onto a cell, facing the way its firmware believes (None: not known yet), for
# the reason given; False where it cannot stand (a cube's cell) or no one put it there
Place = Callable[[Cell, Direction | None, str], bool]


class LabHand:
    """Lifts the robot onto a cell when the loop cannot bring it there itself.

    Args:
        place: lifts the robot onto a cell (`Place`); None where no one is at hand (the
            real robot, unless a person was asked to be): nothing is ever lifted.
        max_lifts: how often the hand may be lent in a run (`LoopState.interventions`
            counts them).
        sight: told that the robot moved.
    """

    def __init__(self, place: Place | None, max_lifts: int, sight: Sight) -> None:
        self.place = place
        self.max_lifts = max_lifts if place is not None else 0
        self.sight = sight

    def lift(
        self,
        st: LoopState,
        target: Cell,
        seen: Cell | None,
        why: str,
        facing: Direction | None = None,
    ) -> dict[str, Any] | None:
        """Lift the robot onto `target`, facing `facing` (the way its firmware believes),
        counted in the loop's state `st` (which also forgets its heading offset and pending
        move): its `intervention` record (with `seen` and `why`), for the step log; None if
        no lift is left, or the robot cannot stand there (a claimed move into a cube), or no
        one lifted it. The state is passed on each lift, not kept: a resume puts a new one in
        the loop."""
        if self.place is None or st.interventions >= self.max_lifts:
            return None
        if not self.place(target, facing, why):
            log.warning("%s, and no hand puts the robot on %s", why, list(target))
            return None
        st.interventions += 1
        st.heading_offset = 0
        st.pending_move = None
        log.warning("%s: the robot is placed on %s by hand", why, list(target))
        self.sight.moved()
        seen_in = None if seen is None else list(seen)
        return {"kind": RecordKind.INTERVENTION, "cell": list(target), "seen": seen_in,
                "reason": why}  # fmt: skip
