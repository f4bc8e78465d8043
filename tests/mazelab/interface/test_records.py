"""The step log's record kinds: plain strings on disk, each command's intent paired with the
kind of its result."""

from __future__ import annotations

import json
import re

import pytest

from mazelab.directions import Direction
from mazelab.interface.records import COMMAND_INTENTS, RecordKind, intent_record, result_record
from mazelab.interface.state import LoopState
from mazelab.link.results import MoveOutcome, MoveResult, Readings
from tests.conftest import REPO_ROOT


def test_a_kind_is_written_and_read_back_as_its_plain_name() -> None:
    line = json.dumps({"kind": RecordKind.RECENTRE_NEEDED})
    assert line == '{"kind": "recentre_needed"}', line
    assert json.loads(line)["kind"] == RecordKind.RECENTRE_NEEDED


@pytest.mark.parametrize("intent", sorted(COMMAND_INTENTS), ids=str)
def test_every_command_intent_has_a_result_kind_of_its_own(intent: RecordKind) -> None:
    result = intent.result
    assert result not in COMMAND_INTENTS, f"{intent}'s result {result} would read as a command"
    expected = "result" if intent is RecordKind.INTENT else f"{intent}_result"
    assert result == expected, f"{intent} is answered by {result}"


def test_only_command_intents_have_a_result_kind() -> None:
    for kind in set(RecordKind) - COMMAND_INTENTS:
        with pytest.raises(ValueError, match=f"a '{kind}' record announces no command"):
            _ = kind.result


def documented_fields() -> dict[str, set[str]]:
    """The step log's table in docs/lab-runs.md: each kind and the fields it documents."""
    text = (REPO_ROOT / "docs" / "lab-runs.md").read_text(encoding="utf-8")
    fields: dict[str, set[str]] = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 3 and re.fullmatch(r"`[a-z_]+`", cells[0]):
            fields[cells[0].strip("`")] = {"kind", *re.findall(r"`([a-z_]+)`", cells[2])}
    return fields


def test_the_docs_list_every_kind_and_no_other() -> None:
    documented = set(documented_fields())
    assert documented == set(RecordKind), (
        f"docs/lab-runs.md lists {sorted(documented - set(RecordKind))} that are not kinds "
        f"and leaves out {sorted(set(RecordKind) - documented)}"
    )


def test_a_learning_steps_records_hold_the_fields_the_docs_list() -> None:
    state = LoopState(cell=(5, 0), trial=2, steps_in_trial=7)
    reading = Readings((9, 9, 9, 9), (True, False, False, False), (30, 30, 30), (False,) * 3,
                       False, Direction.N)  # fmt: skip
    intent = intent_record(state, Direction.E, 0.25)
    result = result_record(
        state, MoveResult(MoveOutcome.BLOCKED, reading, 1.5), (5, 0), 0.0, None, 12.345678
    )
    documented = documented_fields()
    assert set(intent) == documented["intent"], f"intent: {sorted(intent)}"
    assert set(result) == documented["result"], f"result: {sorted(result)}"
    assert (intent["trial"], intent["step"], intent["move"]) == (3, 8, "E"), intent
    assert (result["step"], result["outcome"], result["seen"]) == (7, "BLOCKED", None), result
    assert result["ir"] == [True, False, False, False], result
    assert result["sim_s"] == 12.3457, result
