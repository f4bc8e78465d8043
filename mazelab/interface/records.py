"""The kinds of the step log's records (`steps.jsonl`, a JSON object a line, each with a
"kind"): what the loop and the corrector write before each command and after it. A kind is a
`str`, so a record read back from the file compares equal to it."""

from __future__ import annotations

from enum import StrEnum
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from mazelab.directions import Cell, Direction
    from mazelab.interface.state import LoopState
    from mazelab.link.results import MoveResult


class RecordKind(StrEnum):
    """What a step-log record says."""

    HELLO = "hello"  # before the HELLO at start-up
    HELLO_RESULT = "hello_result"
    INTENT = "intent"  # before a learning step's MOVE
    RESULT = "result"
    CORRECTION = "correction"  # before a MOVE toward the learner's cell
    CORRECTION_RESULT = "correction_result"
    RECENTRE = "recentre"  # before a MOVE out of a cell and back, to its centre
    RECENTRE_RESULT = "recentre_result"
    RETURN = "return"  # before a MOVE of the walk back to the start
    RETURN_RESULT = "return_result"
    UNCONFIRMED = "unconfirmed"  # a MOVED the camera could not confirm
    RECENTRE_NEEDED = "recentre_needed"
    INTERVENTION = "intervention"  # the lab assistant lifted the robot
    HEADING = "heading"  # the robot's heading belief found off
    ALIGN = "align"  # before an ALIGN: the robot squares itself on the grid
    ALIGN_RESULT = "align_result"
    WENT_NOWHERE = "went_nowhere"  # a correction answered MOVED, and the camera saw it stay

    @property
    def result(self) -> RecordKind:
        """The kind of the record written after the command this one announces."""
        if self not in _RESULTS:
            raise ValueError(f"a {self.value!r} record announces no command: it has no result")
        return _RESULTS[self]


_RESULTS = {
    RecordKind.HELLO: RecordKind.HELLO_RESULT,
    RecordKind.INTENT: RecordKind.RESULT,
    RecordKind.CORRECTION: RecordKind.CORRECTION_RESULT,
    RecordKind.RECENTRE: RecordKind.RECENTRE_RESULT,
    RecordKind.RETURN: RecordKind.RETURN_RESULT,
    RecordKind.ALIGN: RecordKind.ALIGN_RESULT,
}
COMMAND_INTENTS = frozenset(_RESULTS)
"""Record kinds written just before a command goes to the robot."""


def intent_record(state: LoopState, direction: Direction, epsilon: float) -> dict[str, Any]:
    """The record before a learning step's MOVE from `state.cell` toward `direction`."""
    return {
        "kind": RecordKind.INTENT,
        "trial": state.trial + 1,
        "step": state.steps_in_trial + 1,
        "cell": list(state.cell),
        "move": direction.name,
        "epsilon": epsilon,
    }


def result_record(
    state: LoopState,
    result: MoveResult,
    cell: Cell,
    reward: float,
    seen: Cell | None,
    sim_s: float,
) -> dict[str, Any]:
    """The record after a learning step: what the robot reported (`result`), the `cell`
    the learner is now in, the cell the camera last `seen` the robot in and the link's
    clock [s]."""
    return {
        "kind": RecordKind.RESULT,
        "trial": state.trial + 1,
        "step": state.steps_in_trial,
        "outcome": result.outcome.name,
        "cell": list(cell),
        "reward": reward,
        "ir": list(result.readings.ir_detected),
        "touch": result.readings.touch,
        "heading": result.readings.heading.name,
        "seen": None if seen is None else list(seen),
        "sim_s": round(sim_s, 4),
    }
