"""Opening a run: its parts made from the config (learner, backend, and the timed link, camera
and client over it), the camera calibrated, the folder and step log opened, the checkpoint
restored or the robot greeted — every command from the first HELLO on is in the log."""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from learners.base import Learner
from learners.schedule import EpsilonSchedule
from mazelab.interface.backends import Backend, open_backend
from mazelab.interface.correction import Corrector
from mazelab.interface.loop import InterfaceLoop
from mazelab.interface.sight import Detector, Sight
from mazelab.interface.state import LoopState
from mazelab.interface.timed import TimedCamera, TimedDetector, TimedLink
from mazelab.link.client import RetryPolicy, RobotClient
from mazelab.maze.io import load_maze
from mazelab.maze.model import Maze
from mazelab.runs.config import RunConfig, read_note
from mazelab.runs.folder import CHECKPOINT, CONFIG, STEPS, StepLog, read_checkpoint
from mazelab.runs.run import Run
from mazelab.seeding import make_rng
from mazelab.simulation.factory import build_learner, build_schedule
from mazelab.simulation.presets import get_preset
from mazelab.simulation.warm_start import init_learner
from mazelab.view.live import FeedCamera, FeedDetector, LiveFeed
from mazelab.vision.locator import calibrated_detector
from mazelab.vision.types import Calibration

log = logging.getLogger(__name__)
TWIN_FLUSH_EVERY_S = 0.2  # the twin's step log reaches the file once its last flush is this old


@dataclass(frozen=True)
class RunParts:
    """What a run is made of before its loop: the config and folder, the maze, the learner
    with its parameters, ε schedule and warm start, the backend and the timed link, camera
    and robot client over it; `feed` is a web view's slot for the latest frame."""

    config: RunConfig
    folder: Path
    maze: Maze
    learner: Learner
    learner_params: dict[str, Any]
    schedule: EpsilonSchedule
    warm_start: dict[str, Any] | None
    backend: Backend
    link: TimedLink
    camera: TimedCamera
    client: RobotClient
    feed: LiveFeed | None
    opened_at_s: float  # perf_counter() when the run began to open


def open_run(
    config: RunConfig, folder: Path, resume: bool = False, feed: LiveFeed | None = None
) -> Run:
    """A run ready to `run()`: on a new run the folder is made once the camera is up; on a
    resume the checkpoint is restored before the step log is cut back to it. Whatever was
    opened is closed again if this fails."""
    parts = make_parts(config, folder, resume, feed)
    try:
        return _start(parts, resume)
    except BaseException:
        parts.backend.close()
        raise


def make_parts(config: RunConfig, folder: Path, resume: bool, feed: LiveFeed | None) -> RunParts:
    """The learner (warm-started, or as the run's config recorded it on a resume) and the
    backend opened, with timed wrappers over its link and camera."""
    opened_at_s = time.perf_counter()
    maze = load_maze(config.maze)
    preset = get_preset(config.preset)
    params = preset.params_for(
        config.learner,
        {k: v for k, v in config.overrides.items() if not k.startswith("epsilon_")},
    )
    schedule = build_schedule(preset.epsilon_for(config.learner, config.overrides))
    learner = build_learner(
        config.learner, maze.n_cells, 4, make_rng(config.seed, "learner"), params
    )
    warm_start = (
        read_note(folder / CONFIG, "warm_start") if resume else init_learner(
            config.init_from, config.learner, learner, schedule, maze, config.overrides
        )
    )  # fmt: skip
    backend = open_backend(config, maze)
    camera = backend.camera if feed is None else FeedCamera(backend.camera, feed)
    link = TimedLink(backend.link)
    return RunParts(
        config, folder, maze, learner, params, schedule, warm_start, backend, link,
        TimedCamera(camera), RobotClient(link, RetryPolicy(retries=config.link_retries)), feed,
        opened_at_s,
    )  # fmt: skip


def _start(parts: RunParts, resume: bool) -> Run:
    """Calibrate, open the folder and its step log, build the loop, then restore the
    checkpoint (a bad one cuts nothing) or greet the robot."""
    config, folder = parts.config, parts.folder
    calibration, found = calibrated_detector(config.detector, parts.camera.grab(), parts.maze)
    detector = TimedDetector(found)
    checkpoint = folder / CHECKPOINT
    saved = read_checkpoint(checkpoint) if resume and checkpoint.exists() else None
    if not resume:
        folder.mkdir(parents=True)
        config.write(folder / CONFIG)
    # Only the real robot needs its intent on disk (and in the file) before a command leaves:
    # the twin's checkpoint holds the whole simulator and a resume cuts the log back to it.
    on_twin = parts.backend.twin is not None
    steps_log = StepLog(
        folder / STEPS,
        fsync=config.fsync and not on_twin,
        flush_every_s=TWIN_FLUSH_EVERY_S if on_twin else 0.0,
    )
    try:
        run = Run(parts, _loop(parts, calibration, detector, steps_log), detector, steps_log)
        if saved is not None:  # first what sends no command
            run.restore(saved)
        if resume:  # back to the checkpoint (no checkpoint: start over, log and all)
            steps_log.cut_to(0 if saved is None else int(saved["records"]))
        if saved is None:
            run.loop.initialise()
            run.loop.begin_trial()
        elif parts.backend.restore is None:
            run.meet_the_robot()
        config.write(folder / CONFIG, robot=run.notes())
    except BaseException:
        steps_log.close()
        raise
    return run


def _loop(
    parts: RunParts, calibration: Calibration, detector: TimedDetector, steps_log: StepLog
) -> InterfaceLoop:
    """The interface loop over the run's client and camera, its records going to the log."""
    config = parts.config
    seen: Detector = detector if parts.feed is None else FeedDetector(detector, parts.feed)
    corrector = Corrector(
        parts.client,
        Sight(parts.camera, calibration, seen),
        LoopState(cell=parts.maze.start, known_free={parts.maze.start}),
        max_corrections=config.max_corrections,
        record=steps_log.append,
        place=parts.backend.place,
        max_interventions=config.interventions,
        in_bounds=parts.maze.in_bounds,
    )
    return InterfaceLoop(
        parts.maze,
        corrector,
        parts.learner,
        parts.schedule,
        max_steps_per_trial=config.max_steps_per_trial,
    )
