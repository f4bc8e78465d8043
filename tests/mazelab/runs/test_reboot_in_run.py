"""A robot that reboots between learning steps (a power glitch) believes N wherever it faces:
the run turns its heading belief with it, and goes on as if nothing had happened."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from mazelab.cli.main import main
from mazelab.interface.records import RecordKind
from mazelab.interface.state import LoopState
from mazelab.runs.config import RunConfig
from mazelab.runs.folder import StepLog
from mazelab.runs.opening import open_run
from mazelab.runs.summary import RunSummary
from mazelab.simulation.simulate import SimulationConfig, run_one

pytestmark = pytest.mark.slow
REBOOT_AFTER_STEPS = (15, 60)  # facing W, then S, as it happens on this run


def test_a_run_through_reboots_takes_the_grid_runs_actions(tmp_path: Path) -> None:
    config = RunConfig(maze="lab-6x6-6", learner="env-dyna", trials=5, seed=0, fsync=False)
    run = open_run(config, tmp_path / "run")
    firmware, steps, facing = run.backend.twin.firmware, [0], []

    def reboot_now_and_then(state: LoopState, trials: int) -> None:
        steps[0] += 1
        if steps[0] in REBOOT_AFTER_STEPS:
            facing.append(firmware.heading.name)
            firmware.reboot()

    try:
        summary = run.run(reboot_now_and_then)
    finally:
        run.close()
    assert facing == ["W", "S"], f"the reboots should find the robot facing W and S: {facing}"
    assert summary["link"]["reboots"] == 2, summary["link"]
    _assert_the_grid_runs_actions_uncorrected(summary)
    records = StepLog.read(tmp_path / "run" / "steps.jsonl")
    headings = [r for r in records if r["kind"] == RecordKind.HEADING]
    assert headings == [
        {"kind": "heading", "reason": "robot rebooted", "offset": 3},
        {"kind": "heading", "reason": "robot rebooted", "offset": 1},
    ], f"the heading belief should turn with each reboot: {headings}"


def test_a_run_with_reboots_as_a_twin_fault_converges_uncorrected(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`--reboots 0.05`: the twin's robot power-cycles before about one command in twenty;
    the summary's line says how often."""
    assert main(["run", "--maze", "lab-6x6-6", "--learner", "env-dyna", "--trials", "5",
                 "--seed", "0", "--no-fsync", "--reboots", "0.05",
                 "--out", str(tmp_path / "run")]) == 0  # fmt: skip
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    reboots = summary["link"]["reboots"]
    assert reboots >= 5, f"too few reboots to show: {summary['link']}"
    assert f"robot reboots {reboots} (each greeted again)" in capsys.readouterr().out
    _assert_the_grid_runs_actions_uncorrected(summary)
    records = StepLog.read(tmp_path / "run" / "steps.jsonl")
    assert any(r.get("reason") == "robot rebooted" for r in records), "no heading turned"


def _assert_the_grid_runs_actions_uncorrected(summary: RunSummary) -> None:
    """The twin run took the grid run's actions (seed 0, 5 trials), and no correction."""
    grid = SimulationConfig(maze="lab-6x6-6", learners=("env-dyna",), seeds=1, trials=5,
                            preset="lab")  # fmt: skip
    assert summary["actions_per_trial"] == run_one(grid, "env-dyna", 0).steps_per_trial, (
        "the rebooted robot went astray: the run's actions differ from the grid run's"
    )
    assert summary["corrections"] == 0, "a move went astray after a reboot and was corrected"
