"""The run folder's files: a step log that survives a torn write, atomic JSON, loop state."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from mazelab.errors import ConfigError
from mazelab.interface.state import COUNTERS, LoopState
from mazelab.runs.folder import StepLog, write_json_atomic


def test_step_log_drops_a_torn_last_line_and_keeps_the_rest(tmp_path: Path) -> None:
    path = tmp_path / "steps.jsonl"
    log = StepLog(path)
    for k in range(3):
        log.append({"kind": "intent", "step": k})
    log.close()
    with path.open("a") as handle:
        handle.write('{"kind": "res')  # the process died mid-write
    assert [r["step"] for r in StepLog.read(path)] == [0, 1, 2]


def test_step_log_names_the_file_and_line_of_a_bad_record(tmp_path: Path) -> None:
    path = tmp_path / "steps.jsonl"
    path.write_text('{"kind": "intent"}\nnot json\n{"kind": "result"}\n')
    with pytest.raises(ConfigError, match=r"steps\.jsonl.*line 2"):
        StepLog.read(path)


def test_step_log_reaches_the_file_before_each_command_and_on_flush(tmp_path: Path) -> None:
    path = tmp_path / "steps.jsonl"
    log = StepLog(path, fsync=False)
    log.append({"kind": "intent", "step": 1})
    assert len(StepLog.read(path)) == 1, "an intent record must be in the file at once"
    log.append({"kind": "result", "step": 1})
    assert len(StepLog.read(path)) == 1, "a result waits for the next command (or a flush)"
    log.append({"kind": "intent", "step": 2})
    assert [r["kind"] for r in StepLog.read(path)] == ["intent", "result", "intent"]
    log.append({"kind": "result", "step": 2})
    log.flush()  # what a checkpoint does before it counts the records
    assert len(StepLog.read(path)) == log.records == 4
    log.append({"kind": "trial_end"})
    log.close()
    assert len(StepLog.read(path)) == 5, "close must write what is still buffered"


def test_the_twins_step_log_reaches_the_file_once_its_last_flush_is_old(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # the twin's checkpoint holds the whole simulator: a command need not wait for the file
    now = [100.0]
    monkeypatch.setattr("mazelab.runs.folder.time.perf_counter", lambda: now[0])
    path = tmp_path / "steps.jsonl"
    log = StepLog(path, fsync=False, flush_every_s=0.2)
    log.append({"kind": "intent", "step": 1})
    assert StepLog.read(path) == [], "an intent 0 s after the last flush waits in the buffer"
    now[0] += 0.25
    log.append({"kind": "result", "step": 1})
    assert StepLog.read(path) == [], "a result never flushes"
    log.append({"kind": "intent", "step": 2})
    assert len(StepLog.read(path)) == 3, "an intent 0.25 s after the last flush reaches the file"
    log.append({"kind": "intent", "step": 3})
    assert len(StepLog.read(path)) == 3, "the flush just now restarted the clock"
    log.flush()  # a checkpoint's flush is never put off
    assert len(StepLog.read(path)) == log.records == 4


def test_truncate_keeps_what_the_checkpoint_covers(tmp_path: Path) -> None:
    path = tmp_path / "steps.jsonl"
    log = StepLog(path, fsync=False)
    for k in range(5):
        log.append({"step": k})
    log.close()
    StepLog.truncate(path, 2)
    assert StepLog.read(path) == [{"step": 0}, {"step": 1}]
    assert not path.with_name("steps.jsonl.tmp").exists()


def test_atomic_json_replaces_the_whole_file(tmp_path: Path) -> None:
    path = tmp_path / "checkpoint.json"
    write_json_atomic(path, {"a": 1})
    write_json_atomic(path, {"b": [1, 2]})
    assert json.loads(path.read_text()) == {"b": [1, 2]}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["checkpoint.json"]


def test_loop_state_round_trips_through_json() -> None:
    state = LoopState(cell=(2, 3), known_free={(5, 0), (2, 3)})
    state.known_blocked = {(2, 3): {0, 2}}
    state.actions_per_trial = [40, 12]
    state.corrections, state.heading_offset, state.pending_move = 4, 1, ((2, 3), 1, (0.25, -0.1))
    state.phases.add("motion", 12.5)
    again = LoopState.from_dict(json.loads(json.dumps(state.state_dict())))
    assert again == state


def test_loop_state_of_0_10_with_lists_loads_the_same() -> None:
    state = LoopState(cell=(2, 3), known_free={(2, 3)})
    state.corrections, state.interventions, state.heading_offset, state.heading_fixes = 4, 2, 3, 1
    state.pending_move = ((2, 3), 1, (0.0, 0.0))  # (0.10.0 kept only clean starts)
    data = state.state_dict()
    old = {
        **{k: v for k, v in data.items() if k not in ("heading_offset", "heading_fixes")},
        "counters": [data["counters"][name] for name in COUNTERS],  # (0.10.0's nine)
        "heading": [3, 1],
        "pending_move": [[2, 3], 1],
    }
    assert LoopState.from_dict(json.loads(json.dumps(old))) == state
