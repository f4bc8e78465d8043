"""Run folders for the web view's tests: a synthetic one (fast) and a real twin run (slow)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from mazelab.maze.io import load_maze
from mazelab.runs.config import RunConfig
from mazelab.runs.folder import CHECKPOINT, CONFIG, STEPS, SUMMARY
from mazelab.runs.launch import start_run
from mazelab.simulation.factory import build_learner
from mazelab.simulation.presets import get_preset

TRIALS = 3


def write_folder(
    folder: Path,
    records: list[dict[str, object]],
    finished: bool,
    link: dict[str, int] | None = None,
) -> np.ndarray:
    """config.yaml, steps.jsonl, a checkpoint with a learner whose Q table is random (returned),
    and summary.json when `finished`; `link` adds to the link's statistics."""
    folder.mkdir(parents=True)
    config = RunConfig(maze="lab-6x6-6", learner="q", trials=2, seed=0)
    config.write(folder / CONFIG)
    with (folder / STEPS).open("w", encoding="utf-8") as handle:
        for record in records:
            handle.write(json.dumps(record) + "\n")
    maze = load_maze("lab-6x6-6")
    params = get_preset("lab").params_for("q")
    learner = build_learner("q", maze.n_cells, 4, np.random.default_rng(0), params)
    q = np.random.default_rng(5).normal(size=(maze.n_cells, 4))
    state = learner.state_dict()
    state["q"] = q.tolist()
    stats = {"frames_sent": 7, "frames_received": 6, "retries": 1, "crc_errors": 2, **(link or {})}
    client = {"stats": stats}
    (folder / CHECKPOINT).write_text(
        json.dumps({"records": len(records), "learner": state, "client": client}), "utf-8"
    )
    if finished:
        summary = {"final_path_length": 12, "total_actions": 2, "link": client["stats"]}
        (folder / SUMMARY).write_text(json.dumps(summary), "utf-8")
    return q


RECORDS: list[dict[str, object]] = [
    {"kind": "hello"},
    {"kind": "intent", "trial": 1, "step": 1, "cell": [5, 0], "move": "E", "epsilon": 0.0},
    {"kind": "result", "trial": 1, "step": 1, "outcome": "MOVED", "cell": [5, 1], "seen": [5, 1]},
    {"kind": "correction", "cell": [5, 1], "move": "N", "target": [4, 1]},
    {"kind": "intent", "trial": 1, "step": 2, "cell": [5, 1], "move": "N", "epsilon": 0.0},
    {"kind": "result", "trial": 1, "step": 2, "outcome": "BLOCKED", "cell": [5, 1], "seen": None},
]


@pytest.fixture
def finished_folder(tmp_path: Path) -> tuple[Path, np.ndarray]:
    """A synthetic finished run folder and its checkpoint's Q table."""
    folder = tmp_path / "run"
    return folder, write_folder(folder, RECORDS, finished=True)


@pytest.fixture(scope="session")
def twin_run_folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real short twin run (lab-6x6-6, env-dyna, 3 trials) to replay."""
    folder = tmp_path_factory.mktemp("view") / "run"
    start_run(RunConfig(maze="lab-6x6-6", learner="env-dyna", trials=TRIALS, seed=0), folder)
    return folder
