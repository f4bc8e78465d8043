"""The camera study's work: for one camera profile and seed, a walk of the robot that counts
right, wrong and not-found cells, then a twin run seen through that camera."""

from __future__ import annotations

import json
import logging
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mazelab.directions import Direction
from mazelab.interface.backends import twin_world
from mazelab.interface.records import RecordKind
from mazelab.maze.graph import shortest_path_length
from mazelab.maze.io import load_maze
from mazelab.maze.model import INCH_M
from mazelab.runs.config import RunConfig
from mazelab.runs.folder import write_json_atomic
from mazelab.runs.settings import TwinSettings
from mazelab.seeding import make_rng
from mazelab.study.piece_log import piece_log
from mazelab.study.stopped import (
    FAILED,
    OK,
    RunStopped,
    run_or_stop,
    step_log_counts,
    stopped_record,
)
from mazelab.study.transfer import settled_trial
from mazelab.vision.grid_view import CalibrationError
from mazelab.vision.locator import RobotLocator

log = logging.getLogger(__name__)
RESULT = "result.json"
WALK_OFFSET_IN = 1.5  # where a move ends: up to this far from the cell centre, any heading


@dataclass(frozen=True)
class CameraSpec:
    """One profile × seed of a camera study."""

    study_dir: str
    maze: str
    profile: str
    seed: int
    learner: str = "env-dyna"
    trials: int = 10
    walk: int = 200
    preset: str = "lab"

    @property
    def key(self) -> str:
        """Its name, also its folder's."""
        return f"{self.profile}-seed{self.seed}"

    @property
    def folder(self) -> Path:
        """Where its files go."""
        return Path(self.study_dir) / "runs" / self.key


def walk_counts(spec: CameraSpec) -> dict[str, Any]:
    """Right, wrong and not-found cells over a random walk of `spec.walk` moves (each ending
    up to WALK_OFFSET_IN from a cell centre, any heading), through the profile's camera."""
    maze = load_maze(spec.maze)
    world = twin_world(maze, spec.seed, spec.profile)
    rng = make_rng(spec.seed, "study/camera-walk")
    counts = {"right": 0, "wrong": 0, "not_found": 0}
    try:
        locator = RobotLocator.for_maze(maze)
        started = time.perf_counter()
        locator.calibrate(world.camera_frame())
        calibrate_s = time.perf_counter() - started
        cell = maze.start
        for _ in range(spec.walk):
            options = [d.step(cell) for d in Direction if maze.is_free(d.step(cell))]
            cell = options[int(rng.integers(len(options)))]
            offset = rng.uniform(-WALK_OFFSET_IN, WALK_OFFSET_IN, 2) * INCH_M
            world.place_robot(cell, Direction(int(rng.integers(4))), offset_m=tuple(offset))
            found = locator.locate(world.camera_frame())
            truth = world.true_cell()
            kind = "not_found" if not found.found else "right" if found.cell == truth else "wrong"
            counts[kind] += 1
    finally:
        world.close()
    return {**counts, "calibrate_s": round(calibrate_s, 3)}


def execute_camera(spec: CameraSpec) -> dict[str, Any]:
    """Do `spec` (or finish it); returns its record: the walk and the run, the walk and the
    run's stop, a stop where the profile's camera cannot see the grid (refused calibration:
    no walk, no run), or the error of a piece that broke."""
    with piece_log(spec.folder):  # the run's warnings go to its folder, not the terminal
        return _execute_camera_piece(spec)


def _execute_camera_piece(spec: CameraSpec) -> dict[str, Any]:
    started = time.perf_counter()
    spec.folder.mkdir(parents=True, exist_ok=True)
    walk: dict[str, Any] | None = None
    try:
        walk = walk_counts(spec)
        record: dict[str, Any] = {"key": spec.key, "status": OK, "result": _run(spec, walk)}
    except CalibrationError as exc:  # the walk's camera cannot see the grid: no run either
        stop = RunStopped(f"CalibrationError: {exc}", step_log_counts(None))
        record = stopped_record(spec.key, stop)
    except RunStopped as stop:  # the profile's outcome: counted, not run again
        record = stopped_record(spec.key, stop)
    except Exception as exc:  # a broken piece is reported, not lost
        log.warning("%s failed: %s", spec.key, exc)
        record = {"key": spec.key, "status": FAILED, "error": f"{type(exc).__name__}: {exc}"}
    if walk is not None and record["status"] != OK:  # the walk's tally stands on its own
        record["walk"] = walk
    record.update(profile=spec.profile, seed=spec.seed,
                  seconds=round(time.perf_counter() - started, 2))  # fmt: skip
    write_json_atomic(spec.folder / RESULT, record)
    return record


def _run(spec: CameraSpec, walk: dict[str, Any]) -> dict[str, Any]:
    """The twin run through the profile's camera, and what the study compares of it."""
    config = RunConfig(
        maze=spec.maze, learner=spec.learner, trials=spec.trials, seed=spec.seed,
        preset=spec.preset, twin=TwinSettings(camera_profile=spec.profile),
    )  # fmt: skip
    summary = run_or_stop(spec.folder / "run", config)
    shortest = shortest_path_length(load_maze(spec.maze))
    actions = summary["actions_per_trial"]
    return {
        "walk": walk,
        "total_actions": summary["total_actions"],
        "final_path": summary["final_path_length"],
        "shortest_path": shortest,
        "on_shortest": summary["final_path_length"] == shortest,
        "settled_trial": settled_trial(actions, shortest),
        "corrections": summary["corrections"],
        "not_seen": _not_seen(spec.folder / "run"),
    }


def _not_seen(folder: Path) -> int:
    """Result records of the run's step log whose camera did not see the robot."""
    count = 0
    with (folder / "steps.jsonl").open(encoding="utf-8") as handle:
        for line in handle:
            record = json.loads(line)
            count += record.get("kind") == RecordKind.RESULT and record.get("seen") is None
    return count
