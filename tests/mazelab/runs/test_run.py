"""`mazelab run` end to end on the twin: convergence against the grid oracle, the run folder,
drift corrections, the real serial path to a served twin, and resume after SIGKILL."""

from __future__ import annotations

import dataclasses
import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import pytest

from mazelab.errors import ConfigError
from mazelab.interface.correction import CorrectionError
from mazelab.interface.records import COMMAND_INTENTS, RecordKind
from mazelab.interface.state import LoopState
from mazelab.maze.graph import shortest_path_length
from mazelab.maze.io import load_maze
from mazelab.runs.config import RunConfig
from mazelab.runs.folder import StepLog
from mazelab.runs.launch import resume_run, start_run
from mazelab.runs.opening import open_run
from mazelab.runs.settings import LabSettings, TwinSettings
from mazelab.runs.summary import RunSummary
from mazelab.simulation.simulate import SimulationConfig, run_one
from tests.hardware.serving import twin_served
from tests.mazelab.interface.test_records import documented_fields

NEAR_MAZE = """\
name: near-6x6
cell_size_in: 6
map: |
  ......
  ......
  ......
  ..G...
  .#....
  S.....
"""
TIMING_KEYS = {
    "wall_seconds", "host_ms_per_step", "timing", "waited_robot_seconds",
    "waited_camera_seconds", "physics_wall_seconds", "render_wall_seconds", "fsync_ms_per_step",
    "vision_ms_per_step",
}  # fmt: skip


def _grid_actions(maze: str, seed: int, trials: int) -> list[int]:
    """The same learner and seed on the grid env: the twin must match it move for move
    whenever no correction was needed."""
    config = SimulationConfig(maze=maze, learners=("q",), seeds=1, trials=trials, preset="lab")
    return run_one(config, "q", seed).steps_per_trial


def _learning(summary: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in summary.items() if k not in TIMING_KEYS}


def _converged_with_logged_corrections(
    config: RunConfig, folder: Path
) -> tuple[RunSummary, list[dict[str, Any]]]:
    """Run `config`; check every correction is logged with its result and the run converged."""
    folder, summary = start_run(config, folder)
    records = StepLog.read(folder / "steps.jsonl")
    corrections = [r for r in records if r["kind"] == "correction"]
    assert summary["corrections"] == len(corrections), "every correction should be logged"
    assert all(r["kind"] == "correction_result" for r in _following(records, "correction"))
    _every_kind_known_and_every_command_answered(records)
    shortest = shortest_path_length(load_maze("lab-6x6-6"))
    assert summary["final_path_length"] == shortest, "the run should still converge"
    return summary, records


def _every_kind_known_and_every_command_answered(records: list[dict[str, Any]]) -> None:
    """Every record's kind is a RecordKind; every command's intent is answered by its result
    (a learning step's after the camera has checked the move: corrections may come between)."""
    kinds = {r["kind"] for r in records}
    assert kinds <= set(RecordKind), f"kinds missing from RecordKind: {kinds - set(RecordKind)}"
    documented = documented_fields()
    for i, record in enumerate(records):
        extra = set(record) - documented[record["kind"]]
        assert not extra, f"record {i} ({record['kind']}) has fields the docs leave out: {extra}"
    for i, record in enumerate(records):
        kind = record["kind"]
        if kind == RecordKind.INTENT:
            after = next(r["kind"] for r in records[i + 1 :] if r["kind"] in ("intent", "result"))
            assert after == RecordKind.RESULT, f"record {i}: an intent answered by {after!r}"
        elif kind in COMMAND_INTENTS:
            after = records[i + 1]["kind"] if i + 1 < len(records) else None
            assert after == RecordKind(kind).result, f"record {i}: {kind!r} answered by {after!r}"


@pytest.mark.slow
def test_missed_lines_are_moves_made_then_recentred_and_the_run_still_converges(
    tmp_path: Path,
) -> None:
    config = RunConfig(
        maze="lab-6x6-6", trials=25, seed=2, fsync=False, twin=TwinSettings(line_miss=0.02)
    )
    summary, records = _converged_with_logged_corrections(config, tmp_path / "run")
    assert summary["timeouts"] > 0, "2 % missed tape crossings should leave the robot short"
    steps = [i for i, r in enumerate(records) if r["kind"] in ("intent", "result")]
    arrived = [
        result for intent, result in zip(steps[::2], steps[1::2], strict=True)
        if records[result]["outcome"] == "TIMEOUT"
        and records[result]["cell"] != records[intent]["cell"]
    ]  # fmt: skip
    assert len(arrived) == summary["timeouts_arrived"] > 0, (
        "a drive past an unseen tape should time out in its cell, and count as a move made"
    )
    for i in arrived:
        assert records[i]["seen"] == records[i]["cell"], "the camera should have seen it there"
        until_next = records[i + 1 : next((k for k in steps if k > i), len(records))]
        assert any(r["kind"] == "recentre_needed" for r in until_next), (
            f"record {i}: a robot stopped short of the centre should be recentred"
        )


@pytest.mark.slow
def test_servo_drift_is_caught_by_vision_and_the_run_still_converges(tmp_path: Path) -> None:
    # a 1 % gain difference between the servos: the robot arcs off its cell centres; the
    # camera sees it off centre and the loop recentres it (the firmware core's squaring on the
    # tape keeps it out of wrong cells), every recentre logged
    config = RunConfig(
        maze="lab-6x6-6", trials=25, seed=0, fsync=False, twin=TwinSettings(drift=0.01)
    )
    folder, summary = start_run(config, tmp_path / "run")
    records = StepLog.read(folder / "steps.jsonl")
    needed = [r for r in records if r["kind"] == "recentre_needed"]
    done = [r for r in needed if r.get("ir_way", "seen") is not None]  # a way out was found
    assert summary["recentres"] == len(done) > 0, "the drift should be seen off centre"
    assert summary["corrections"] == sum(r["kind"] == "correction" for r in records)
    assert summary["interventions"] == 0, "1 % drift needs no hand"
    shortest = shortest_path_length(load_maze("lab-6x6-6"))
    assert summary["final_path_length"] == shortest, "the run should still converge"


def _following(records: list[dict[str, Any]], kind: str) -> list[dict[str, Any]]:
    return [records[i + 1] for i, r in enumerate(records) if r["kind"] == kind]


@pytest.fixture
def near_maze(tmp_path: Path) -> Path:
    path = tmp_path / "near.yaml"
    path.write_text(NEAR_MAZE)
    return path


@pytest.fixture
def served_twin(near_maze: Path) -> Iterator[tuple[str, str]]:
    """`mazelab twin serve --pty --camera-port 0`: yields (device, camera URL)."""
    with twin_served("--maze", str(near_maze), "--speed", "50", "--camera-port", "0") as twin:
        assert twin.camera_url is not None
        yield twin.device, twin.camera_url


@pytest.mark.slow
def test_real_backend_runs_through_pyserial_against_a_served_twin(
    served_twin: tuple[str, str], near_maze: Path, tmp_path: Path
) -> None:
    device, camera = served_twin
    config = RunConfig(
        maze=str(near_maze), trials=3, seed=0, backend="real",
        lab=LabSettings(port=device, camera=camera),
    )  # fmt: skip
    folder, summary = start_run(config, tmp_path / "real")
    assert summary["backend"] == "real"
    assert summary["final_path_length"] == shortest_path_length(load_maze(str(near_maze)))
    assert summary["link"]["frames"] > 2 * summary["total_actions"]
    assert summary["actions_per_trial"] == _grid_actions(str(near_maze), 0, 3)
    assert (folder / "summary.json").exists()


@pytest.mark.slow
def test_a_real_backend_resume_greets_corrects_and_logs_it(
    served_twin: tuple[str, str], near_maze: Path, tmp_path: Path
) -> None:
    """Stopped after 10 steps (5 past its last checkpoint), the run resumes on the real
    backend: the robot is greeted again and brought back to the checkpoint's cell, and the
    step log holds those commands, so its corrections add up to the summary's."""
    device, camera = served_twin
    config = RunConfig(
        maze=str(near_maze), trials=3, seed=0, backend="real", checkpoint_every=5,
        lab=LabSettings(port=device, camera=camera),
    )  # fmt: skip
    folder = tmp_path / "real"

    def stop_after_ten(state: Any, trials: int) -> None:
        if state.total_actions >= 10:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        start_run(config, folder, stop_after_ten)
    assert (folder / "checkpoint.json").exists()
    summary = resume_run(folder)
    records = StepLog.read(folder / "steps.jsonl")
    hellos = [i for i, r in enumerate(records) if r["kind"] == "hello"]
    assert len(hellos) == 2, "a first HELLO, and one on resuming"
    assert hellos[0] == 0, "the step log opens before the first HELLO"
    assert records[hellos[1] + 1]["kind"] == "hello_result"
    corrections = [r for r in records if r["kind"] == "correction"]
    assert summary["corrections"] == len(corrections)
    assert summary["firmware"] == "c"
    assert summary["final_path_length"] == shortest_path_length(load_maze(str(near_maze)))


def _cli_run(args: list[str]) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-m", "mazelab", "run", *args],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip


def _kill_after(proc: subprocess.Popen[str], steps: Path, records: int) -> None:
    """SIGKILL the run once its step log holds `records` lines (or it ended)."""
    deadline = time.monotonic() + 120
    while proc.poll() is None and time.monotonic() < deadline:
        if steps.exists() and steps.read_bytes().count(b"\n") >= records:
            os.kill(proc.pid, signal.SIGKILL)
            break
        time.sleep(0.005)
    proc.wait(timeout=30)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_resume_after_sigkill_equals_the_uninterrupted_run(
    seed: int, near_maze: Path, tmp_path: Path
) -> None:
    common = ["--maze", str(near_maze), "--trials", "4", "--seed", str(seed),
              "--line-miss", "0.05", "--checkpoint-every", "7"]  # fmt: skip
    whole = _cli_run([*common, "--out", str(tmp_path / "whole")])
    assert whole.wait(timeout=300) == 0, whole.stderr.read() if whole.stderr else ""
    expected = json.loads((tmp_path / "whole" / "summary.json").read_text())
    total_records = len(StepLog.read(tmp_path / "whole" / "steps.jsonl"))
    kill_at = int(np.random.default_rng(seed).integers(5, total_records - 5))
    killed = tmp_path / "killed"
    _kill_after(_cli_run([*common, "--out", str(killed)]), killed / "steps.jsonl", kill_at)
    assert not (killed / "summary.json").exists(), "the run was meant to die before the end"
    if (killed / "checkpoint.json").exists():  # the log holds every record it counts
        counted = json.loads((killed / "checkpoint.json").read_text())["records"]
        logged = len(StepLog.read(killed / "steps.jsonl"))
        assert logged >= counted, f"checkpoint counts {counted} records, the log has {logged}"
    resumed = _cli_run(["--resume", str(killed)])
    assert resumed.wait(timeout=300) == 0, resumed.stderr.read() if resumed.stderr else ""
    got = json.loads((killed / "summary.json").read_text())
    assert _learning(got) == _learning(expected), f"killed after {kill_at} records"
    q_whole = json.loads((tmp_path / "whole" / "checkpoint.json").read_text())["learner"]
    q_resumed = json.loads((killed / "checkpoint.json").read_text())["learner"]
    assert q_resumed == q_whole, "the Q table after resuming differs"
    assert StepLog.read(killed / "steps.jsonl") == StepLog.read(tmp_path / "whole" / "steps.jsonl")
    for folder in (tmp_path / "whole", killed):  # earlier physics files are removed
        named = json.loads((folder / "checkpoint.json").read_text())["twin_bullet"]
        left = sorted(f.name for f in folder.glob("twin-*.bullet"))
        assert left == [named], f"{folder.name}: {left}, the checkpoint names {named}"


@pytest.mark.slow
def test_when_corrections_run_out_the_lab_hand_places_the_robot_and_says_so(
    tmp_path: Path,
) -> None:
    # 2 % missed lines leave the robot in wrong cells; with one correction allowed each time,
    # the lab hand is needed whenever one is not enough
    config = RunConfig(
        maze="lab-6x6-6", trials=25, seed=0, fsync=False, max_corrections=1,
        interventions=50, twin=TwinSettings(line_miss=0.02),
    )  # fmt: skip
    folder, summary = start_run(config, tmp_path / "run")
    placed = [r for r in StepLog.read(folder / "steps.jsonl") if r["kind"] == "intervention"]
    assert summary["interventions"] == len(placed) >= 1
    reasons = {r["reason"] for r in placed}
    assert "corrections ran out" in reasons, f"each hand says why it was lent: {reasons}"
    assert summary["trials"] == 25, "every trial reached the goal"
    assert summary["final_path_length"] is not None, "and the learner has a path"
    strict = dataclasses.replace(config, interventions=0)
    with pytest.raises(CorrectionError, match="cannot be brought to cell"):
        start_run(strict, tmp_path / "strict")
    assert (tmp_path / "strict" / "checkpoint.json").exists(), "kept for --resume"
    assert not (tmp_path / "strict" / "summary.json").exists()


@pytest.mark.slow
def test_a_hand_after_a_resume_counts_in_the_resumed_state(tmp_path: Path) -> None:
    """A resume puts a new loop state in the loop (as `Run.restore` does); a hand lent after
    it counts there and clears that state's heading offset. In 0.17.0 the hand kept the
    state it was built with: after a resume it counted in the old one (so the run could lend
    more hands than allowed) and left the new one's offset, and the resumed run steered off
    what the uninterrupted one did."""
    config = RunConfig(maze="lab-6x6-6", trials=1, seed=0, fsync=False, interventions=1)
    run = open_run(config, tmp_path / "run")
    try:
        loop = run.loop
        resumed = LoopState.from_dict(loop.state.state_dict())
        resumed.heading_offset = 3
        loop.state = resumed
        assert loop.corrector._lend_a_hand(loop.state.cell, None, "a test"), "a hand is left"
        assert (resumed.interventions, resumed.heading_offset) == (1, 0), (
            f"counted {resumed.interventions}, offset {resumed.heading_offset}"
        )
        assert not loop.corrector._lend_a_hand(loop.state.cell, None, "a test"), (
            "one hand was allowed, and it has been lent"
        )
    finally:
        run.close()


@pytest.mark.slow
def test_record_writes_the_camera_frames_of_the_run(tmp_path: Path) -> None:
    video = tmp_path / "run.avi"
    config = RunConfig(maze="lab-6x6-6", trials=2, seed=0, fsync=False, record=str(video))
    _, summary = start_run(config, tmp_path / "run")
    capture = cv2.VideoCapture(str(video))
    frames = int(capture.get(cv2.CAP_PROP_FRAME_COUNT))
    ok, first = capture.read()
    capture.release()
    assert ok, f"{video} cannot be read back"
    assert frames >= summary["total_actions"], (
        f"{frames} frames for {summary['total_actions']} actions: a look per step expected"
    )
    assert first.shape[:2] == (480, 512), f"frame shape {first.shape}"


def _stopped_after_eight_actions(maze: Path, folder: Path, trials: int) -> Path:
    """A twin run on `maze`, checkpointed every 5 steps, stopped by Ctrl-C after 8 actions."""
    config = RunConfig(maze=str(maze), trials=trials, seed=0, checkpoint_every=5)

    def stop_after_eight(state: Any, trials: int) -> None:
        if state.total_actions >= 8:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        start_run(config, folder, stop_after_eight)
    return folder


@pytest.mark.parametrize("damage", ["missing", "truncated"])
def test_a_resume_from_bad_physics_is_one_line_and_cuts_nothing(
    damage: str, near_maze: Path, tmp_path: Path
) -> None:
    """The twin's .bullet file gone or cut short: the resume is refused naming it, and the
    step log (records past the checkpoint too) is as the stopped run left it."""
    folder = _stopped_after_eight_actions(near_maze, tmp_path / "run", trials=3)
    bullet = folder / json.loads((folder / "checkpoint.json").read_text())["twin_bullet"]
    if damage == "missing":
        bullet.unlink()
    else:
        bullet.write_bytes(bullet.read_bytes()[:1000])
    before = (folder / "steps.jsonl").read_bytes()
    counted = json.loads((folder / "checkpoint.json").read_text())["records"]
    assert before.count(b"\n") > counted, "the stop should leave records past the checkpoint"
    with pytest.raises(ConfigError) as raised:
        resume_run(folder)
    assert raised.value.field == "twin_bullet"
    assert str(bullet) in str(raised.value)
    assert (folder / "steps.jsonl").read_bytes() == before, "the refused resume cut the log"


def test_a_resume_removes_physics_files_the_checkpoint_does_not_name(
    near_maze: Path, tmp_path: Path
) -> None:
    """A run killed between writing a new .bullet and removing the old one leaves a stray
    file the checkpoint does not name; the resume takes it away (and keeps the named one)."""
    folder = _stopped_after_eight_actions(near_maze, tmp_path / "run", trials=2)
    named = json.loads((folder / "checkpoint.json").read_text())["twin_bullet"]
    stray = folder / "twin-00000001.bullet"
    stray.write_bytes((folder / named).read_bytes())
    resume_run(folder)
    assert not stray.exists(), "the stray physics file is still there"
    final = json.loads((folder / "checkpoint.json").read_text())["twin_bullet"]
    assert sorted(f.name for f in folder.glob("twin-*.bullet")) == [final]


@pytest.mark.slow
def test_a_study_run_cut_short_before_its_first_checkpoint_starts_over(tmp_path: Path) -> None:
    from mazelab.runs.launch import run_or_resume

    config = RunConfig(maze="lab-6x6-6", learner="env-dyna", trials=2, seed=0)
    whole = run_or_resume(tmp_path / "whole", config)
    cut = tmp_path / "cut"
    cut.mkdir()
    (cut / "steps.jsonl").write_text('{"kind": "hello"}\n', encoding="utf-8")  # killed early
    again = run_or_resume(cut, config)
    assert again["actions_per_trial"] == whole["actions_per_trial"], "the same seed, other steps"
    assert run_or_resume(cut, config) == again, "a finished run is read back, not run again"
