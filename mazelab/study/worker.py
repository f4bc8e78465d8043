"""One study run, as a worker executes it: the learning run (resumed if it was cut short),
the IR characterisation of its surfaces, and a result record written beside it — or the
stop of a run that stopped, or the error of a piece that broke."""

from __future__ import annotations

import logging
import time
from typing import Any

from mazelab.directions import Direction
from mazelab.interface.backends import ir_detection_curve
from mazelab.interface.records import RecordKind
from mazelab.maze.io import load_maze
from mazelab.maze.model import Maze
from mazelab.runs.config import RunConfig
from mazelab.runs.folder import StepLog, write_json_atomic
from mazelab.runs.settings import TwinSettings
from mazelab.runs.summary import RunSummary
from mazelab.study.piece_log import piece_log
from mazelab.study.plan import RunSpec
from mazelab.study.stopped import FAILED, OK, RunStopped, run_or_stop, stopped_record

log = logging.getLogger(__name__)
RESULT = "result.json"


def execute(spec: RunSpec) -> dict[str, Any]:
    """Run `spec` (or pick up where it was cut short) and return its result record; a run
    that stops, or a piece that breaks, is a record with the reason, never an exception."""
    with piece_log(spec.folder):  # the run's warnings go to its folder, not the terminal
        return _execute_piece(spec)


def _execute_piece(spec: RunSpec) -> dict[str, Any]:
    started = time.perf_counter()
    try:
        summary = _learning_run(spec)
        curves = _curves(spec)
        ir = ir_errors(StepLog.read(spec.folder / "run" / "steps.jsonl"), load_maze(spec.maze))
        record: dict[str, Any] = {
            "key": spec.key,
            "status": OK,
            "result": _result(summary, curves, ir),
            "run_wall_seconds": summary["wall_seconds"],
        }
    except RunStopped as stop:  # an outcome of the setting: counted, not run again
        record = stopped_record(spec.key, stop)
    except Exception as exc:  # a failed run is reported with its error, not lost
        log.warning("run %s failed: %s", spec.key, exc)
        record = {"key": spec.key, "status": FAILED, "error": f"{type(exc).__name__}: {exc}"}
    record["spec"] = vars(spec).copy()
    record["wall_seconds"] = time.perf_counter() - started
    write_json_atomic(spec.folder / RESULT, record)
    return record


def _learning_run(spec: RunSpec) -> RunSummary:
    config = RunConfig(
        maze=spec.maze, learner=spec.learner, trials=spec.trials, seed=spec.seed,
        preset=spec.preset, fsync=False,
        twin=TwinSettings(
            noise_scale=spec.noise_scale, roughness_scale=spec.roughness_scale,
            camera_profile=spec.camera_profile,
        ),
    )  # fmt: skip
    return run_or_stop(spec.folder / "run", config)


def _curves(spec: RunSpec) -> dict[str, list[float]]:
    """Front-IR detection against distance for each surface the setting has (none when
    `probe_readings` is 0)."""
    if spec.probe_readings <= 0:
        return {}
    surfaces = ("smooth", "rough") if spec.surface == "mixed" else (spec.surface,)
    out: dict[str, list[float]] = {}
    for surface in surfaces:
        curve = ir_detection_curve(
            surface,
            spec.roughness_scale,
            seed=spec.seed,
            readings=spec.probe_readings,
            noise_scale=spec.noise_scale,
        )
        out[surface] = list(curve.rates)
        out[f"{surface}_distances_in"] = list(curve.distances_in)
        out[f"{surface}_false_negative"] = [curve.false_negative]
        out[f"{surface}_false_positive"] = [curve.false_positive]
    return out


def ir_errors(records: list[dict[str, Any]], maze: Maze) -> dict[str, float]:
    """IR verdicts of the learning moves against the true maze: a false positive is BLOCKED
    toward a free cell, a false negative anything else toward a wall or cube."""
    fp = fn = free = blocked = 0
    pending: dict[str, Any] | None = None
    for record in records:
        if record["kind"] == RecordKind.INTENT:
            pending = record
        elif record["kind"] == RecordKind.RESULT and pending is not None:
            cell = (int(pending["cell"][0]), int(pending["cell"][1]))
            target = Direction[pending["move"]].step(cell)
            truly_blocked = not maze.in_bounds(target) or not maze.is_free(target)
            said_blocked = record["outcome"] == "BLOCKED"
            blocked += truly_blocked
            free += not truly_blocked
            fp += said_blocked and not truly_blocked
            fn += truly_blocked and not said_blocked
            pending = None
    return {
        "moves_toward_free": free,
        "moves_toward_blocked": blocked,
        "false_positives": fp,
        "false_negatives": fn,
        "false_positive_rate": fp / free if free else 0.0,
        "false_negative_rate": fn / blocked if blocked else 0.0,
    }


def settle_trial(actions: list[int], final_path: int | None) -> int | None:
    """The first trial (1-based) from which every trial took the final greedy path's length;
    None if the path never settled."""
    if final_path is None or not actions or actions[-1] != final_path:
        return None
    t = len(actions)
    while t > 1 and actions[t - 2] == final_path:
        t -= 1
    return t


def _result(
    summary: RunSummary, curves: dict[str, list[float]], ir: dict[str, float]
) -> dict[str, Any]:
    """What the study compares (deterministic: no wall times)."""
    return {
        "total_actions": summary["total_actions"],
        "actions_per_trial": summary["actions_per_trial"],
        "final_path_length": summary["final_path_length"],
        "shortest_path": summary["shortest_path"],
        "settle_trial": settle_trial(summary["actions_per_trial"], summary["final_path_length"]),
        "corrections": summary["corrections"],
        "interventions": summary["interventions"],
        "bumps": summary["bumps"],
        "blocked": summary["blocked"],
        "touches": summary["touches"],
        "timeouts": summary["timeouts"],
        "timeouts_arrived": summary["timeouts_arrived"],
        "ir": ir,
        "detection": curves,
    }
