"""The fault study: faults by name and size, refused in one line when unknown; a small study
on the twin whose records agree with each run folder's own files, a run that stops counted as
an outcome, and a resume that redoes nothing."""

from __future__ import annotations

import json
from collections import deque
from pathlib import Path

import pytest

from mazelab.cli.main import main
from mazelab.errors import ConfigError
from mazelab.maze.io import load_maze
from mazelab.study.executors import LocalPool
from mazelab.study.fault_study import FaultStudy, run_faults
from mazelab.study.faults import Fault, execute_fault, parse_fault
from mazelab.study.stopped import step_log_counts


def test_a_fault_takes_its_default_size_or_the_one_given() -> None:
    assert parse_fault("drift") == Fault((("drift", "0.03"),)) == Fault.named("drift")
    assert parse_fault("line-miss=0.1") == Fault((("line-miss", "0.1"),))
    assert parse_fault("none").label == "none"
    assert parse_fault("rough=3").label == "rough-3"
    twin = parse_fault("rough=3").twin()
    assert (twin.surface, twin.noise_scale) == ("rough", 3.0), twin
    assert parse_fault("camera").twin().camera_profile == "webcam"
    assert parse_fault("byte-loss").twin().byte_loss == 0.05


def test_faults_joined_by_a_plus_come_together() -> None:
    both = parse_fault("camera=webcam+drift=0.02")
    assert both.label == "camera-webcam+drift-0.02"
    twin = both.twin()
    assert (twin.camera_profile, twin.drift) == ("webcam", 0.02), twin
    assert parse_fault("line-miss+rough").twin().line_miss == 0.05


@pytest.mark.parametrize(
    ("text", "says"),
    [
        ("gremlins", "allowed: none, drift[=0.03], line-miss[=0.05]"),
        ("drift=0.7", "allowed: drift: -0.5 < drift < 0.5"),
        ("drift=fast", "drift=fast (allowed: drift: a number)"),
        ("byte-loss=2", "allowed: byte-loss: a probability 0..1"),
        ("camera=pinhole-deluxe", "camera=pinhole-deluxe"),
        ("none=1", "none alone, without a size"),
        ("none+drift", "none alone, without a size"),
        ("drift+drift=0.01", "each fault once in a combination"),
        ("camera+drift=0.9", "drift=0.9 (allowed: drift: -0.5 < drift < 0.5"),
    ],
)
def test_an_unknown_fault_or_a_size_it_does_not_take_is_one_line(text: str, says: str) -> None:
    with pytest.raises(ConfigError) as caught:
        parse_fault(text)
    message = str(caught.value)
    assert message.startswith("field '--faults'") and says in message, message  # noqa: PT018
    assert "\n" not in message


def test_a_fault_given_twice_or_an_unknown_learner_is_refused() -> None:
    with pytest.raises(ConfigError, match="each fault and size once"):
        FaultStudy(faults=(Fault.named("drift"), parse_fault("drift")))
    with pytest.raises(ConfigError, match="--learners"):
        FaultStudy(learners=("sarsa-9000",))


def test_the_cli_refuses_a_bad_fault_before_any_folder(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "study"
    assert main(["study", "faults", "--faults", "drift=lots", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert "--faults" in err and "drift=lots" in err and len(err.splitlines()) == 1, err  # noqa: PT018
    assert not out.exists(), "a refused study left a folder"


def _bfs_length(maze_name: str) -> int:
    """Moves on a shortest path from the start to a goal, by BFS over free cells."""
    maze = load_maze(maze_name)
    seen = {maze.start: 0}
    queue = deque([maze.start])
    while queue:
        cell = queue.popleft()
        if cell in maze.goals:
            return seen[cell]
        r, c = cell
        for nxt in ((r - 1, c), (r + 1, c), (r, c - 1), (r, c + 1)):
            if nxt not in seen and maze.is_free(nxt):
                seen[nxt] = seen[cell] + 1
                queue.append(nxt)
    raise AssertionError(f"{maze_name}: no path")


@pytest.mark.slow
def test_a_small_fault_study_counts_what_each_run_folder_holds(tmp_path: Path) -> None:
    study = FaultStudy(
        mazes=("lab-6x6-6",), learners=("env-dyna",),
        faults=(Fault(), parse_fault("drift"), parse_fault("byte-loss=1")),
        seeds=1, trials=3,
    )  # fmt: skip
    summary = run_faults(study, tmp_path, LocalPool(1, execute_fault))
    assert summary["failed"] == 0, summary
    shortest = _bfs_length("lab-6x6-6")
    for label in ("none", "drift-0.03"):
        piece = tmp_path / "runs" / f"lab-6x6-6-env-dyna-{label}-seed0"
        result = json.loads((piece / "result.json").read_text())["result"]
        run = json.loads((piece / "run" / "summary.json").read_text())
        assert result["finished"] and result["stop"] is None, result  # noqa: PT018
        assert (piece / "log.txt").exists(), f"{label}: the piece has no log of its own"
        for key in ("corrections", "interventions", "total_actions", "timeouts"):
            assert result[key] == run[key], f"{label}: {key} {result[key]} != the run's {run[key]}"
        assert result["on_shortest"] == (run["final_path_length"] == shortest), (label, run)
        # the step log says the same as the summary (what a stopped run is counted from)
        counted = step_log_counts(piece / "run")
        for key in ("corrections", "interventions", "total_actions", "trials_done"):
            want = run["trials"] if key == "trials_done" else run[key]
            assert counted[key] == want, f"{label}: the step log gives {key} {counted[key]}"
    dead = tmp_path / "runs" / "lab-6x6-6-env-dyna-byte-loss-1-seed0"
    stopped = json.loads((dead / "result.json").read_text())
    assert stopped["status"] == "ok", "a stopped run is an outcome, not a failed piece"
    assert not stopped["result"]["finished"], stopped
    assert stopped["result"]["stop"].startswith("LinkDown: robot does not answer"), stopped
    assert stopped["result"]["total_actions"] == 0 and not (dead / "run").exists()  # noqa: PT018
    by_fault = summary["by_fault"]
    assert by_fault["byte-loss-1"]["stops"] == {"LinkDown": 1}, by_fault["byte-loss-1"]
    assert by_fault["none"]["finished"]["count"] == 1, by_fault["none"]
    assert summary["all"]["finished"] == {"count": 2, "n": 3, "ci95": [0.2077, 0.9385]}
    assert (tmp_path / "faults.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", "no faults.png"
    report = (tmp_path / "report.md").read_text(encoding="utf-8")
    assert "| byte-loss-1 | 1 | 0 of 1 (0–79%) |" in report, report
    assert "| all | 3 | 2 of 3 (21–94%) |" in report, report
    assert (
        "- lab-6x6-6-env-dyna-byte-loss-1-seed0 (after 0 actions, 0 trials at the goal): LinkDown"
        in report
    )
    stamp = (dead / "result.json").stat().st_mtime_ns
    again = run_faults(study, tmp_path, LocalPool(1, execute_fault), retry_failed=True)
    assert again["by_fault"] == summary["by_fault"]
    assert (dead / "result.json").stat().st_mtime_ns == stamp, "a stopped run was run again"
