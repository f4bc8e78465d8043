"""A run's summary: what it learned, what it cost, and where the time went (summary.json)."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NotRequired, TypedDict, cast

import numpy as np

from mazelab.directions import Cell
from mazelab.interface.state import LoopState
from mazelab.link.client import RobotClient
from mazelab.link.frames import PROTOCOL_VERSION
from mazelab.link.messages import core_version
from mazelab.runs.config import RunConfig
from mazelab.vision.types import Calibration


@dataclass(frozen=True)
class RunTiming:
    """Wall-clock figures of one run [s], and the host's own time per step [ms]."""

    wall_s: float
    host_ms_per_step: float
    vision_ms_per_step: float  # the part of host_ms_per_step that finds the robot in frames
    fsync_ms_per_step: float  # waiting on the disk: intent records and checkpoints (not host)
    waited_robot_s: float  # the twin: simulating the robot
    waited_camera_s: float  # the twin: rendering
    physics_wall_s: float
    render_wall_s: float
    sim_s: float | None  # the twin's virtual clock; None on the real robot
    physics_steps: int  # the twin's physics steps (0 on the real robot)


class RobotNotes(TypedDict):
    """What answered HELLO (and what a warm start carried over): written to config.yaml
    beside the settings, and into the summary."""

    firmware: str  # "c": the robot's C core; "other"
    firmware_name: str
    protocol: int
    warm_start: NotRequired[dict[str, Any]]


class RunSummary(RobotNotes):
    """summary.json: what a run learned, what it cost and where the time went (a dict, its
    keys a type: a misspelt one is a type error)."""

    maze: str
    learner: str
    learner_params: dict[str, Any]
    preset: str
    backend: str
    seed: int
    trials: int
    actions_per_trial: list[int]
    total_actions: int
    final_path_length: int | None
    final_path: list[list[int]] | None
    shortest_path: int
    corrections: int
    recentres: int
    interventions: int
    aligns: int  # the robot squared itself (ALIGN; since 0.26.0)
    heading_fixes: int
    bumps: int
    blocked: int
    touches: int
    timeouts: int
    timeouts_arrived: int
    return_moves: int
    gave_up: int
    link: dict[str, int]
    timing: dict[str, dict[str, float]]
    robot_seconds: float
    sim_seconds: float | None
    wall_seconds: float
    host_ms_per_step: float
    vision_ms_per_step: float
    fsync_ms_per_step: float
    waited_robot_seconds: float
    waited_camera_seconds: float
    physics_wall_seconds: float
    render_wall_seconds: float
    physics_steps: int
    true_cell_at_end: list[int] | None  # the twin's true cell at the end (None: the lab's)
    servo_trim_per_mille: int | None  # the firmware's learned trim at the end (STATUS; None: none)
    camera: dict[str, Any]  # the calibration the run's vision used (`camera_record`)


def robot_record(client: RobotClient) -> RobotNotes:
    """What answered HELLO: the firmware ("c" for the robot's C core, on the twin or the
    Handy Board), its name as it gave it (core version and platform) and the protocol."""
    name = client.firmware or ""
    return {
        "firmware": "c" if core_version(name) is not None else "other",
        "firmware_name": name,
        "protocol": PROTOCOL_VERSION,
    }


def camera_record(calibration: Calibration, grab_retries: int) -> dict[str, Any]:
    """What calibration found: the tape crossings fitted, their residual, the cell's size in
    pixels, the lens, which way the frame shows the maze, the share of the free inner lines
    that show tape, and how far the inner crossings' own fit lies from the grid [cells];
    and the grabs the camera tried again (a frame it dropped)."""
    share, gap = calibration.lines_on_tape, calibration.inner_fit_gap_cells
    return {
        "tape_crossings": calibration.points,
        "rms_px": round(calibration.rms_px, 3),
        "pixels_per_cell": round(calibration.pixels_per_cell(), 2),
        "lens_k1": round(calibration.lens.k1, 4),
        "lens_k2": round(calibration.lens.k2, 4),
        "seen_as": calibration.seen_as,
        "lines_on_tape": None if share is None else round(share, 3),
        "inner_fit_gap_cells": None if gap is None else round(gap, 4),
        "grab_retries": grab_retries,
    }


def run_summary(
    config: RunConfig,
    robot: RobotNotes,
    learner_params: dict[str, Any],
    st: LoopState,
    path: list[Cell] | None,
    shortest: int,
    link: dict[str, Any],
    timing: RunTiming,
    camera: dict[str, Any],
    true_cell_at_end: list[int] | None = None,
    servo_trim_per_mille: int | None = None,
) -> RunSummary:
    """The summary record of a run whose loop state is `st` and greedy path `path`."""
    steps = max(st.total_actions, 1)
    return {
        "maze": config.maze,
        "learner": config.learner,
        "learner_params": learner_params,
        "preset": config.preset,
        "backend": config.backend,
        **robot,
        "seed": config.seed,
        "trials": st.trial,
        "actions_per_trial": st.actions_per_trial,
        "total_actions": st.total_actions,
        "final_path_length": None if path is None else len(path) - 1,
        "final_path": None if path is None else [list(c) for c in path],
        "shortest_path": shortest,
        "corrections": st.corrections,
        "recentres": st.recentres,
        "interventions": st.interventions,
        "aligns": st.aligns,
        "heading_fixes": st.heading_fixes,
        "bumps": st.bumps,
        "blocked": st.blocked,
        "touches": st.touches,
        "timeouts": st.timeouts,
        "timeouts_arrived": st.timeouts_arrived,
        "return_moves": st.return_moves,
        "gave_up": st.gave_up,
        "link": {
            "frames": link["frames_sent"] + link["frames_received"],
            "retries": link["retries"],
            "crc_errors": link["crc_errors"],
            **link,
        },
        "timing": st.phases.per_step(steps),
        "robot_seconds": st.phases.robot_s(),
        "sim_seconds": timing.sim_s,
        "wall_seconds": timing.wall_s,
        "host_ms_per_step": timing.host_ms_per_step,
        "vision_ms_per_step": timing.vision_ms_per_step,
        "fsync_ms_per_step": timing.fsync_ms_per_step,
        "waited_robot_seconds": timing.waited_robot_s,
        "waited_camera_seconds": timing.waited_camera_s,
        "physics_wall_seconds": timing.physics_wall_s,
        "render_wall_seconds": timing.render_wall_s,
        "physics_steps": timing.physics_steps,
        "true_cell_at_end": true_cell_at_end,
        "servo_trim_per_mille": servo_trim_per_mille,
        "camera": camera,
    }


def read_summary(path: Path) -> RunSummary:
    """A finished run's summary.json, as the run wrote it."""
    return cast(RunSummary, json.loads(path.read_text(encoding="utf-8")))


def plain_json(value: Any) -> Any:
    """`value` with numpy scalars turned into Python numbers and tuples into lists."""
    if isinstance(value, dict):
        return {k: plain_json(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [plain_json(v) for v in value]
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    return value
