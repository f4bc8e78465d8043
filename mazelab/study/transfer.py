"""The transfer study's runs: for each learner, seed and k, a learner pretrained on the maze
(on the grid or the twin), then a twin run on a copy with k obstacles moved, warm (from the
pretrained learner) and cold (from scratch) — the twin standing in for the robot."""

from __future__ import annotations

import dataclasses
import json
import logging
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mazelab.maze.generate import move_obstacles
from mazelab.maze.graph import shortest_path_length
from mazelab.maze.io import load_maze, save_maze
from mazelab.runs.config import RunConfig
from mazelab.runs.folder import write_json_atomic
from mazelab.runs.settings import TwinSettings
from mazelab.seeding import make_rng
from mazelab.simulation.simulate import SimulationConfig, run_one
from mazelab.study.piece_log import piece_log
from mazelab.study.stopped import (
    FAILED,
    OK,
    STOPPED,
    RunStopped,
    run_or_stop,
    step_log_counts,
    stopped_record,
)

log = logging.getLogger(__name__)
RESULT = "result.json"
PRETRAIN_PLACES = ("grid", "twin")
SETTLED_FACTOR = 1.5  # a trial within this many times the shortest path counts as settled


@dataclass(frozen=True)
class TransferSpec:
    """One piece of work: a pretraining (mode "pretrain"), or a twin run warm or cold."""

    study_dir: str
    maze: str
    learner: str
    seed: int
    mode: str  # pretrain, warm, cold
    moved: int = 0
    pretrain: str = "grid"
    pretrain_trials: int = 25
    trials: int = 25
    preset: str = "lab"
    camera_profile: str = "ideal"  # the twin camera of its twin runs

    @property
    def key(self) -> str:
        """Its name, also its folder's."""
        if self.mode == "pretrain":
            return f"pretrain-{self.learner}-seed{self.seed}"
        return f"{self.learner}-k{self.moved}-seed{self.seed}-{self.mode}"

    @property
    def folder(self) -> Path:
        """Where its files go."""
        return Path(self.study_dir) / "runs" / self.key

    def source(self) -> Path:
        """The pretrained learner a warm run starts from."""
        pre = self.pretraining()
        if self.pretrain == "grid":
            return pre.folder / f"{self.learner}-seed{self.seed}.json"
        return pre.folder / "run"

    def pretraining(self) -> TransferSpec:
        """The pretraining piece of this learner and seed."""
        return dataclasses.replace(self, mode="pretrain", moved=0)


def moved_maze(spec: TransferSpec) -> Path:
    """The seed's maze with k obstacles moved (the same for the warm and the cold run)."""
    path = Path(spec.study_dir) / "mazes" / f"k{spec.moved}-seed{spec.seed}.yaml"
    if not path.exists():
        base = load_maze(spec.maze)
        rng = make_rng(spec.seed, f"transfer/moved-{spec.moved}")
        maze = move_obstacles(base, spec.moved, rng, name=f"{base.name}-k{spec.moved}")
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f"{path.name}.{os.getpid()}.tmp")
        save_maze(maze, tmp)
        os.replace(tmp, path)  # two workers may both write it: the same file either way
    return path


def execute_transfer(spec: TransferSpec) -> dict[str, Any]:
    """Do `spec` (or finish it); returns its record: the result, a twin run's stop, or the
    error of a piece that broke."""
    with piece_log(spec.folder):  # the run's warnings go to its folder, not the terminal
        return _execute_transfer_piece(spec)


def _execute_transfer_piece(spec: TransferSpec) -> dict[str, Any]:
    started = time.perf_counter()
    spec.folder.mkdir(parents=True, exist_ok=True)
    try:
        result = _pretrain(spec) if spec.mode == "pretrain" else _twin_run(spec)
        record: dict[str, Any] = {"key": spec.key, "status": OK, "result": result}
    except RunStopped as stop:  # an outcome: counted, not run again
        record = stopped_record(spec.key, stop)
    except Exception as exc:  # a failed run is reported with its error, not lost
        log.warning("%s failed: %s", spec.key, exc)
        record = {"key": spec.key, "status": FAILED, "error": f"{type(exc).__name__}: {exc}"}
    record.update(
        learner=spec.learner, seed=spec.seed, mode=spec.mode, moved=spec.moved,
        seconds=round(time.perf_counter() - started, 2),
    )  # fmt: skip
    write_json_atomic(spec.folder / RESULT, record)
    return record


def _pretrain(spec: TransferSpec) -> dict[str, Any]:
    if spec.pretrain == "grid":
        config = SimulationConfig(
            maze=spec.maze, learners=(spec.learner,), seeds=1, trials=spec.pretrain_trials,
            preset=spec.preset, save_learners=str(spec.folder), first_seed=spec.seed,
        )  # fmt: skip
        grid = run_one(config, spec.learner, spec.seed)
        return {"total_actions": grid.total_steps, "final_path": grid.final_path}
    summary = run_or_stop(spec.source(), RunConfig(
        maze=spec.maze, learner=spec.learner, trials=spec.pretrain_trials, seed=spec.seed,
        preset=spec.preset, twin=TwinSettings(camera_profile=spec.camera_profile),
    ))  # fmt: skip
    return {"total_actions": summary["total_actions"], "final_path": summary["final_path_length"]}


def twin_run_config(spec: TransferSpec) -> RunConfig:
    """The settings of a warm or cold twin run on the seed's maze with k obstacles moved."""
    return RunConfig(
        maze=str(moved_maze(spec)), learner=spec.learner, trials=spec.trials,
        seed=spec.seed + 1000,  # the robot's run draws other numbers than its pretraining
        preset=spec.preset, init_from=str(spec.source()) if spec.mode == "warm" else None,
        twin=TwinSettings(camera_profile=spec.camera_profile),
    )  # fmt: skip


def _twin_run(spec: TransferSpec) -> dict[str, Any]:
    if spec.mode == "warm":
        _check_pretrained(spec.pretraining())
    config = twin_run_config(spec)
    summary = run_or_stop(spec.folder / "run", config)
    shortest = shortest_path_length(load_maze(config.maze))
    actions = summary["actions_per_trial"]
    return {
        "total_actions": summary["total_actions"],
        "actions_per_trial": actions,
        "settled_trial": settled_trial(actions, shortest),
        "final_path": summary["final_path_length"],
        "shortest_path": shortest,
        "corrections": summary["corrections"],
        "refused_moves": summary["blocked"],
        "collisions": summary["touches"],
        "same_layout": (summary.get("warm_start") or {}).get("same_layout"),
    }


def _check_pretrained(pre: TransferSpec) -> None:
    """A warm run starts only from a pretraining that finished: one stopped on the twin would
    hand it a half-trained learner (its last checkpoint's), so the warm run stops too."""
    path = pre.folder / RESULT
    record = json.loads(path.read_text(encoding="utf-8")) if path.exists() else {}
    if record.get("status") == STOPPED:
        raise RunStopped(f"its pretraining stopped ({record['stop']})", step_log_counts(None))


def settled_trial(actions_per_trial: list[int], shortest: int) -> int | None:
    """The first trial from which every trial took at most SETTLED_FACTOR × the shortest
    path (1-based; None if the last trial did not)."""
    settled = None
    for k, actions in enumerate(actions_per_trial, start=1):
        settled = (settled or k) if actions <= SETTLED_FACTOR * shortest else None
    return settled
