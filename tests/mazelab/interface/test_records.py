"""The step log's record kinds: plain strings on disk, each command's intent paired with the
kind of its result."""

from __future__ import annotations

import json
import re

import pytest

from mazelab.interface.records import COMMAND_INTENTS, RecordKind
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
