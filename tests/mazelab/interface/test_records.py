"""The step log's record kinds: plain strings on disk, each command's intent paired with the
kind of its result."""

from __future__ import annotations

import json

import pytest

from mazelab.interface.records import COMMAND_INTENTS, RecordKind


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
