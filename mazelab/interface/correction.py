"""Vision checks and corrections (paper §3.2): which cell the camera sees the robot in, and
the moves that bring it to the cell the learner believes it is in.

A correction routes over cells the camera has seen the robot in, around moves refused twice;
a robot past a line's reach backs out the far side first; one off its cell centre drives out
and back across the tape on that axis (`recentring`); one that refuses every way, or runs
out of moves, squares itself. When that fails, a lab hand (the twin's, or a person asked)
may lift the robot where it belongs."""

from __future__ import annotations

import logging
from collections.abc import Callable
from functools import partial
from typing import Any

from mazelab.directions import Cell, Direction
from mazelab.errors import MazelabError
from mazelab.interface.attempts import TRIES_PER_EDGE, Attempts
from mazelab.interface.heading import HeadingBelief
from mazelab.interface.lab_hand import LabHand, Place
from mazelab.interface.recentring import recentre
from mazelab.interface.records import RecordKind
from mazelab.interface.routes import Edge, off_border
from mazelab.interface.sight import Sight
from mazelab.interface.squaring import SelfSquaring
from mazelab.interface.state import LoopState
from mazelab.link.client import RobotClient
from mazelab.link.port import Link
from mazelab.link.results import REFUSALS, MoveOutcome, MoveResult, Readings

log = logging.getLogger(__name__)
SKIP_LINE_CELLS = 0.15  # this far toward a side, the line sensors are at its tape already
REFUSALS_BEFORE_A_HAND = 8  # refusals in a row toward cells stood in: askew, or wedged


class CorrectionError(MazelabError):
    """Vision and the learner could not be brought to agree."""


class UnconfirmedCellError(CorrectionError):
    """The robot claimed a move into a cell it cannot be brought to (an obstacle, say)."""


class Corrector:
    """Commands the robot, over one client, onto the cell the learner believes it is in,
    until the camera (its `sight`) sees it there.

    Args:
        client: the robot's client (its link's clock times the phases).
        sight: what the camera says of the robot.
        state: the loop's state: the cells known free or blocked, the heading belief, the
            counters and phase times this changes.
        max_corrections: commands to try before a hand is lent, or the run stops.
        record: the step log's hook (every command is logged before and after).
        place: a lab hand that lifts the robot onto a cell (`lab_hand.Place`).
        max_interventions: how often that hand may be lent in a run.
        in_bounds: whether a cell is on the maze (the IR must see its border); without it a
            refusal's readings are not matched against the map.
    """

    def __init__(
        self,
        client: RobotClient,
        sight: Sight,
        state: LoopState,
        *,
        max_corrections: int = 12,
        record: Callable[[dict[str, Any]], None] | None = None,
        place: Place | None = None,
        max_interventions: int = 0,
        in_bounds: Callable[[Cell], bool] | None = None,
    ) -> None:
        self.client = client
        self.link: Link = client.link
        self.sight = sight
        self.state = state
        self.max_corrections = max_corrections
        self.record = record or (lambda _: None)
        self.hand = LabHand(place, max_interventions, sight)
        self.in_bounds = in_bounds
        self.heading = HeadingBelief(in_bounds)
        timed_correction = partial(self.timed, "correction")
        self.squaring = SelfSquaring(client, sight, self._record_if, timed_correction)
        client.on_reboot = self._robot_rebooted

    def _robot_rebooted(self, turned: int) -> None:
        """The robot rebooted where it stood: its firmware now believes N where it believed
        `turned` quarter turns clockwise of N, so the heading belief turns by as much."""
        st = self.state
        self._record_if(self.heading.take(st, (st.heading_offset + turned) % 4, "robot rebooted"))

    def timed(self, phase: str, action: Callable[[], Any]) -> Any:
        """Run `action`, adding its simulated and wall time to `phase`."""
        return self.state.phases.timed(phase, self.link.now_s, action)

    def look(self) -> Cell | None:
        """The cell the camera sees the robot in (`Sight.look`); every cell it is seen in is
        known to be free."""
        cell = self.sight.look()
        if cell is not None:
            self.state.known_free.add(cell)
        return cell

    def _lend_a_hand(self, target: Cell, seen: Cell | None, why: str) -> bool:
        """The lab hand lifts the robot onto `target` (`LabHand.lift`, logged); False if not."""
        lifted = self.hand.lift(self.state, target, seen, why, self.client.heading)
        self._record_if(lifted)
        return lifted is not None

    def _record_if(self, record: dict[str, Any] | None) -> None:
        """Write `record` to the step log, if there is one."""
        if record is not None:
            self.record(record)

    def recentre(self, cell: Cell) -> None:
        """The robot off `cell`'s centre driven out and back across the tape on that axis
        (`recentring.recentre`)."""
        recentre(self, cell)

    def out_and_back(self, cell: Cell, out: Direction) -> bool:
        """Drive from `cell` to its neighbour `out` and back (recentres); not back if the
        robot did not go (False; a time-out in the neighbour, `timed_out_in`, went)."""
        result = self.timed("correction", partial(self.drive, cell, out, RecordKind.RECENTRE))
        went = result.outcome is MoveOutcome.MOVED or self.timed_out_in(result, out.step(cell))
        if went:
            back = partial(self.drive, out.step(cell), out.opposite, RecordKind.RECENTRE)
            self.timed("correction", back)
        return went

    def _looked_in(self) -> Cell | None:
        """A look, and what it shows of the heading belief (`HeadingBelief.after_look`)."""
        seen: Cell | None = self.timed("vision", self.look)
        self._record_if(self.heading.after_look(self.state, seen, self.sight))
        return seen

    def timed_out_in(self, result: MoveResult, cell: Cell) -> bool:
        """Whether `result` is a time-out after which the camera sees the robot in `cell`, where
        the MOVE was sent: its line sensors missed the tape, it crept on short of the centre."""
        if result.outcome is not MoveOutcome.TIMEOUT:
            return False
        return bool(self.timed("vision", self.look) == cell)

    def bring_to(self, target: Cell, recentre: bool = True) -> int:
        """Command the robot until vision sees it on `target`, near its centre; returns the
        corrections made. A move the robot refuses twice (or answers MOVED to and stays) is
        routed around (or, with no way round, the robot steps aside to a known-free cell and
        tries again). When the moves run out, the robot squares itself for one more round,
        then a hand lifts it or the correction stops (`_hand_or_stop`)."""
        made = 0
        attempts = Attempts()
        squared = False  # the robot squared itself once its corrections ran out
        while True:
            seen = self._looked_in()
            self._went_nowhere(attempts.judge_move(seen))
            if seen == target:
                if recentre:
                    self.recentre(target)
                return made
            if made >= self.max_corrections:
                if not squared and seen is not None and self._square(seen):
                    squared, made = True, 0  # one more round, square
                    continue
                self._hand_or_stop(target, seen, made)
                made = 0
                continue
            made += 1
            if seen is None:
                self._off_border(target)
            else:
                self._step_toward(seen, target, attempts)

    def _square(self, cell: Cell) -> bool:
        """The robot on `cell` squares itself (`SelfSquaring.square`): False if it may not."""
        return self.squaring.square(self.state, cell, self.heading)

    def _hand_or_stop(self, target: Cell, seen: Cell | None, made: int) -> None:
        """A correction's `made` moves ran out: a hand lifts the robot onto `target`, else
        UnconfirmedCellError (the camera never saw it there) or CorrectionError."""
        if self._lend_a_hand(target, seen, "corrections ran out"):
            return
        if target not in self.state.known_free:  # a claim the camera never saw
            raise UnconfirmedCellError(
                f"the robot cannot be brought to cell {list(target)}, where the camera has "
                f"never seen it, in {made} corrections"
            )
        raise CorrectionError(
            f"the robot cannot be brought to cell {list(target)}: the camera sees it in "
            f"{'no cell' if seen is None else list(seen)} after {made} corrections"
        )

    def _step_toward(self, seen: Cell, target: Cell, attempts: Attempts) -> None:
        """One correction from `seen` toward `target`, over known-free cells and around moves
        refused twice (counted in `attempts`); a robot already past the line toward that side
        backs out the far side first, unless that back-out was refused twice, or twice left
        it as far past (`Attempts.judge_back_out`)."""
        direction = attempts.first_step(seen, target, self.state.known_free)
        back = direction.opposite
        past_cells = self.sight.offset_toward(direction)
        attempts.judge_back_out((seen, back), past_cells)  # the last one, by this look
        worth = attempts.worth_backing_out((seen, back))
        if past_cells > SKIP_LINE_CELLS and worth and back.step(seen) in self.state.known_free:
            self.state.recentres += 1  # out the far side and in again
            went = self.out_and_back(seen, back)
            attempts.backed_out_along((seen, back), went, past_cells)
            return
        before = self.state.refusals_in_a_row, self.state.aligns_since_moved
        result = self.timed(
            "correction", partial(self.drive, seen, direction, RecordKind.CORRECTION, target)
        )
        self.state.corrections += 1
        if result.outcome is MoveOutcome.MOVED:
            attempts.moved = ((seen, direction), result.readings, *before)
            return
        refusals = attempts.refuse((seen, direction))
        if (
            target not in self.state.known_free
            and direction.step(seen) == target
            and refusals >= TRIES_PER_EDGE
        ):
            raise UnconfirmedCellError(
                f"cell {list(target)} refuses the robot and the camera has never seen it there"
            )

    def _went_nowhere(self, judged: tuple[Edge, Readings, int, int] | None) -> None:
        """A correction answered MOVED, yet the look after it sees the robot in the cell it
        left (`Attempts.judge_move`; None: it went): logged, and toward a cell stood in, a
        refusal, counted on from before the move (a robot wedged answers MOVED each time)."""
        if judged is None:
            return
        (cell, direction), readings, refusals, aligns = judged
        self.record({"kind": RecordKind.WENT_NOWHERE, "cell": list(cell), "move": direction.name})
        if direction.step(cell) in self.state.known_free:
            self.state.refusals_in_a_row, self.state.aligns_since_moved = refusals, aligns
            self._refused_toward_free(cell, readings)

    def _off_border(self, target: Cell) -> None:
        """A disc the camera saw on a cell border but would not place (a robot stopped on
        the tape): drive it off the tape into a cell, where it can be placed (a correction)."""
        floor = self.sight.refused_floor_point()  # a disc seen, but not trusted
        edge = None if floor is None else off_border(floor, target, self.state.known_free)
        if edge is not None:
            self.timed("correction", partial(self.drive, *edge, RecordKind.CORRECTION, target))
            self.state.corrections += 1

    # -- heading --------------------------------------------------------------------------
    def drive(
        self, cell: Cell, physical: Direction, purpose: RecordKind | None = None,
        target: Cell | None = None,
    ) -> MoveResult:  # fmt: skip
        """MOVE so that the robot goes `physical` on the floor, whatever its own heading
        belief is off by; remember the move so the next look can check where it went. With a
        `purpose` (correction, recentre, return) the command is logged before and after."""
        st = self.state
        command = Direction((int(physical) - st.heading_offset) % 4)
        if purpose is not None:
            intent: dict[str, Any] = {"kind": purpose, "cell": list(cell), "move": physical.name}
            if target is not None:
                intent["target"] = list(target)
            self.record(intent)
        start = self.sight.offset_in_cell() if self.sight.seen_in_a_cell() else None
        self.sight.moved()
        result = self.client.move(command)
        if purpose is not None:
            self.record({"kind": purpose.result, "outcome": result.outcome.name})
        moved = result.outcome is MoveOutcome.MOVED
        offset = None if start is None else (round(start[0], 4), round(start[1], 4))
        st.pending_move = (cell, int(physical), offset) if moved and offset is not None else None
        if moved:
            st.refusals_in_a_row = st.aligns_since_moved = 0
        elif result.outcome in REFUSALS and physical.step(cell) in st.known_free:
            self._refused_toward_free(cell, result.readings)
        return result

    def _refused_toward_free(self, cell: Cell, readings: Readings) -> None:
        """A move from `cell` toward a cell the robot has stood in was refused: no obstacle,
        so the heading belief may be off (`HeadingBelief.after_refusal`). After
        REFUSALS_BEFORE_A_HAND in a row the robot squares itself (`SelfSquaring`), or if it
        did since it last moved a hand sets it square on `cell`; with none, CorrectionError."""
        st = self.state
        st.refusals_in_a_row += 1
        log.info("a move from %s refused toward a cell stood in (%d in a row)", cell,
                 st.refusals_in_a_row)  # fmt: skip
        self._record_if(self.heading.after_refusal(st, cell, readings))
        if st.refusals_in_a_row < REFUSALS_BEFORE_A_HAND:
            return
        st.refusals_in_a_row = 0
        if self._square(cell):
            return
        if not self._lend_a_hand(cell, cell, f"{REFUSALS_BEFORE_A_HAND} refusals in a row"):
            raise CorrectionError(
                f"the robot on {list(cell)} refused {REFUSALS_BEFORE_A_HAND} moves in a row "
                "toward cells it has stood in, and no hand is left: it may stand askew, or be "
                "wedged"
            )
