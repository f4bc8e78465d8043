"""Warm starts: a learner begins from another run's learned state (`--init-from`).

A source is a run folder (twin or real: its checkpoint and config), a checkpoint file, or a
saved learner (`mazelab simulate --save-learners`, one JSON file per learner and seed). What is
carried over: the Q table, and where the learner has them its model (DYNA: transitions,
predecessors, the priority queue) and its bump memory (environmental information); ε
continues from where the source's schedule stood unless the run sets an `epsilon_*` of its
own. On another layout of the same size the bump memory is dropped — an obstacle that moved
away would stay "blocked" forever — and the model is kept: real steps overwrite what changed.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from learners.base import Learner
from learners.schedule import EpsilonSchedule
from mazelab.errors import ConfigError
from mazelab.maze.io import load_maze
from mazelab.maze.model import Maze

SAVED_KIND = "mazelab-learner"
FIELD = "--init-from"


@dataclass(frozen=True)
class LearnerSource:
    """A learned state read from disk, with the maze it was learned on."""

    path: str
    learner: str
    maze: dict[str, Any]  # name, rows, cols, obstacles [[r, c], ...]
    state: dict[str, Any]
    schedule: dict[str, Any] | None


def maze_record(maze: Maze) -> dict[str, Any]:
    """What a saved learner keeps of its maze: name, size and layout."""
    return {
        "name": maze.name,
        "rows": maze.rows,
        "cols": maze.cols,
        "obstacles": sorted([list(o.cell) for o in maze.obstacles]),
    }


def save_learner(
    path: Path, learner_name: str, maze: Maze, learner: Learner, schedule: EpsilonSchedule
) -> None:
    """Write one learner's state, its ε schedule and its maze as a warm-start source."""
    data = {
        "kind": SAVED_KIND,
        "learner": learner_name,
        "maze": maze_record(maze),
        "state": learner.state_dict(),
        "schedule": schedule.state_dict(),
    }
    path.write_text(json.dumps(data) + "\n", encoding="utf-8")


def read_source(path: Path) -> LearnerSource:
    """A run folder, a checkpoint.json (its config.yaml beside it) or a saved learner."""
    folder_checkpoint = path / "checkpoint.json"
    file = folder_checkpoint if path.is_dir() else path
    if not file.is_file():
        what = f"{path} has no checkpoint.json" if path.is_dir() else f"{path} does not exist"
        saved = sorted((path / "learners").glob("*.json")) if path.is_dir() else []
        if saved:  # a `simulate --save-learners` folder: say which files it holds
            what += f"; it is a simulation's: give one of its learners, such as {saved[0]}"
        raise ConfigError(FIELD, what, allowed="a run folder, a checkpoint.json or a saved learner")
    try:
        data = json.loads(file.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise ConfigError(FIELD, f"cannot read {file}: {exc}") from None
    if isinstance(data, dict) and data.get("kind") == SAVED_KIND:
        return LearnerSource(
            str(path), str(data["learner"]), dict(data["maze"]), dict(data["state"]),
            data.get("schedule"),
        )  # fmt: skip
    if not isinstance(data, dict) or "learner" not in data or "records" not in data:
        raise ConfigError(FIELD, f"{file} is neither a checkpoint nor a saved learner")
    config = _run_config(file.parent / "config.yaml")
    return LearnerSource(
        str(path), str(config["learner"]), maze_record(load_maze(str(config["maze"]))),
        dict(data["learner"]), data.get("schedule"),
    )  # fmt: skip


def _run_config(path: Path) -> dict[str, Any]:
    """The learner and maze of the run a checkpoint belongs to."""
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        raise ConfigError(FIELD, f"cannot read the checkpoint's {path}: {exc}") from None
    if not isinstance(data, dict) or "learner" not in data or "maze" not in data:
        raise ConfigError(FIELD, f"{path} names no learner and maze")
    return data


def init_learner(
    init_from: str | None,
    learner_name: str,
    learner: Learner,
    schedule: EpsilonSchedule,
    maze: Maze,
    overrides: dict[str, Any],
) -> dict[str, Any] | None:
    """`warm_start` from `init_from` (None: a cold start); an `epsilon_*` override restarts ε."""
    if not init_from:
        return None
    restart = any(k.startswith("epsilon_") for k in overrides)
    return warm_start(read_source(Path(init_from)), learner_name, learner, schedule, maze, restart)


def warm_start(
    source: LearnerSource,
    learner_name: str,
    learner: Learner,
    schedule: EpsilonSchedule,
    maze: Maze,
    restart_epsilon: bool = False,
) -> dict[str, Any]:
    """Load `source` into `learner` (and ε's position into `schedule`); returns what was
    carried over, for config.yaml and the summary. Another learner or another maze size is
    a ConfigError naming both."""
    if source.learner != learner_name:
        raise ConfigError(
            FIELD, f"{source.path} holds a {source.learner!r} learner, this run's is "
            f"{learner_name!r}", allowed=f"a source learned by {learner_name}",
        )  # fmt: skip
    size, theirs = (maze.rows, maze.cols), (source.maze["rows"], source.maze["cols"])
    if size != theirs:
        raise ConfigError(
            FIELD, f"{source.path} was learned on a {theirs[0]}x{theirs[1]} maze "
            f"({source.maze['name']}), this run's is {size[0]}x{size[1]} ({maze.name})",
            allowed="a source of the same size",
        )  # fmt: skip
    learner.load_state_dict(source.state)
    learner.end_trial()  # a checkpoint taken mid-trial: that attempt is over
    same_layout = source.maze["obstacles"] == maze_record(maze)["obstacles"]
    forgotten = () if same_layout else learner.forget_layout()
    carried = [part for part in learner.state_parts() if part not in forgotten]
    dropped = [f"{part} (another layout)" for part in forgotten]
    if source.schedule is not None and not restart_epsilon:
        schedule.successes = int(source.schedule["successes"])
        carried.append(f"epsilon position ({schedule.successes} found paths: {schedule.value})")
    else:
        dropped.append("epsilon position (restarted)")
    return {
        "source": source.path,
        "source_maze": source.maze["name"],
        "same_layout": same_layout,
        "carried": carried,
        "dropped": dropped,
    }
