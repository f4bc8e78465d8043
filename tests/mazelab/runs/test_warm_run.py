"""`mazelab run --init-from`: a twin run seeded by another twin run (and by a grid learner)
carries its learner over, says so in config.yaml and the summary, and resumes like any run."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from mazelab.maze.graph import shortest_path_length
from mazelab.maze.io import load_maze
from mazelab.runs.config import RunConfig, read_note
from mazelab.runs.folder import StepLog
from mazelab.runs.launch import resume_run, start_run
from mazelab.simulation.simulate import SimulationConfig, run_one


@pytest.mark.slow
def test_a_twin_run_seeds_another_which_resumes_like_any_run(tmp_path: Path) -> None:
    source, first = start_run(
        RunConfig(maze="lab-6x6-6", learner="env-dyna", trials=4, seed=0), tmp_path / "source"
    )
    config = RunConfig(maze="lab-6x6-6", learner="env-dyna", trials=4, seed=1,
                       init_from=str(source), checkpoint_every=5)  # fmt: skip
    whole_folder, whole = start_run(config, tmp_path / "whole")
    note = read_note(whole_folder / "config.yaml", "warm_start")
    assert note["source"] == str(source)
    assert note["carried"][:3] == ["Q table", "model", "bump memory"]
    assert whole["warm_start"] == note
    assert whole["total_actions"] < first["total_actions"], (whole["total_actions"], first)

    def stop_after_ten(state: Any, trials: int) -> None:
        if state.total_actions >= 10:
            raise KeyboardInterrupt

    stopped = tmp_path / "stopped"
    with pytest.raises(KeyboardInterrupt):
        start_run(config, stopped, stop_after_ten)
    resumed = resume_run(stopped)
    assert resumed["warm_start"] == note, "the resumed run still says where it started from"
    assert resumed["actions_per_trial"] == whole["actions_per_trial"]
    assert StepLog.read(stopped / "steps.jsonl") == StepLog.read(whole_folder / "steps.jsonl")
    q_a = json.loads((stopped / "checkpoint.json").read_text())["learner"]
    q_b = json.loads((whole_folder / "checkpoint.json").read_text())["learner"]
    assert q_a == q_b


@pytest.mark.slow
def test_a_grid_learner_seeds_a_twin_run(tmp_path: Path) -> None:
    sim = SimulationConfig(maze="lab-6x6-6", learners=("q",), seeds=1, trials=25, preset="lab",
                           save_learners=str(tmp_path))  # fmt: skip
    grid = run_one(sim, "q", 0)
    _, summary = start_run(
        RunConfig(maze="lab-6x6-6", learner="q", trials=3, seed=0,
                  init_from=str(tmp_path / "q-seed0.json")), tmp_path / "twin",
    )  # fmt: skip
    assert summary["warm_start"]["source_maze"] == "lab-6x6-6"
    per_trial_cold = grid.steps_per_trial[:3]
    assert sum(summary["actions_per_trial"]) < sum(per_trial_cold), (summary, per_trial_cold)
    assert summary["final_path_length"] == shortest_path_length(load_maze("lab-6x6-6"))
