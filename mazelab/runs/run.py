"""`mazelab run`: build the loop from a RunConfig, keep the run folder, resume, summarise."""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from mazelab.interface.backends import Backend, open_backend
from mazelab.interface.correction import Corrector, Detector
from mazelab.interface.loop import InterfaceLoop
from mazelab.interface.state import LoopState
from mazelab.interface.timed import TimedCamera, TimedDetector, TimedLink
from mazelab.link.client import RobotClient
from mazelab.link.results import Readings
from mazelab.maze.graph import shortest_path_length
from mazelab.maze.io import load_maze
from mazelab.runs.collector import quiet_collector
from mazelab.runs.config import RunConfig, read_note
from mazelab.runs.folder import (
    CHECKPOINT,
    CONFIG,
    STEPS,
    SUMMARY,
    StepLog,
    read_checkpoint,
    write_json_atomic,
)
from mazelab.runs.report import final_path, write_plots
from mazelab.runs.summary import RunTiming, plain_json, robot_record, run_summary
from mazelab.seeding import make_rng
from mazelab.simulation.factory import build_learner, build_schedule
from mazelab.simulation.presets import get_preset
from mazelab.simulation.warm_start import init_learner
from mazelab.view.live import FeedCamera, FeedDetector, LiveFeed
from mazelab.vision.detect_disc import one_opencv_thread
from mazelab.vision.locator import calibrated_detector

log = logging.getLogger(__name__)
Progress = Callable[[LoopState, int], None]


class Run:
    """One run: its folder, backend, client, learner and loop."""

    def __init__(
        self, config: RunConfig, folder: Path, resume: bool = False, feed: LiveFeed | None = None
    ) -> None:
        self.config = config
        self.feed = feed  # a web view's slot for the latest frame (never waited on)
        self.folder = folder
        self.maze = load_maze(config.maze)
        preset = get_preset(config.preset)
        params = preset.params_for(
            config.learner,
            {k: v for k, v in config.overrides.items() if not k.startswith("epsilon_")},
        )
        eps = preset.epsilon_for(config.learner, config.overrides)
        self.schedule = build_schedule(eps)
        self.learner = build_learner(
            config.learner, self.maze.n_cells, 4, make_rng(config.seed, "learner"), params
        )
        self.learner_params = params
        self.warm_start = (
            read_note(folder / CONFIG, "warm_start") if resume else init_learner(
                config.init_from, config.learner, self.learner, self.schedule, self.maze,
                config.overrides,
            )
        )  # fmt: skip
        self.backend: Backend = open_backend(config, self.maze)
        self.link = TimedLink(self.backend.link)
        camera = self.backend.camera
        self.camera = TimedCamera(camera if feed is None else FeedCamera(camera, feed))
        self.client = RobotClient(self.link)
        self.steps_log: StepLog | None = None
        self.loop: InterfaceLoop | None = None
        self.resume = resume
        self.started_wall = time.perf_counter()
        self.session_steps = 0  # steps run by this process (a resumed run counts its own)
        self.loop_wall_s = self.loop_waited_s = 0.0
        self.loop_vision_s = 0.0  # the host's time in the detector during the loop
        self.detector: TimedDetector | None = None
        self.snapshot_wall_s = 0.0
        self.checkpoint_sync_s = 0.0  # fsyncs of checkpoint.json: waiting on the disk
        self.bullet_name: str | None = None  # the twin's physics file beside the checkpoint

    # -- set-up ---------------------------------------------------------------------------
    def start(self) -> None:
        """Calibrate, open the run folder and its step log, then greet the robot (or restore
        the checkpoint): every command from the first HELLO on is in the log."""
        frame = self.camera.grab()
        calibration, found = calibrated_detector(self.config.detector, frame, self.maze)
        self.detector = TimedDetector(found)
        detector: Detector = (
            self.detector if self.feed is None else FeedDetector(self.detector, self.feed)
        )
        corrector = Corrector(
            self.client,
            self.camera,
            calibration,
            detector,
            LoopState(cell=self.maze.start, known_free={self.maze.start}),
            max_corrections=self.config.max_corrections,
            record=self._record,
            place=self.backend.place,
            max_interventions=self.config.interventions,
        )
        self.loop = InterfaceLoop(
            self.maze,
            corrector,
            self.learner,
            self.schedule,
            max_steps_per_trial=self.config.max_steps_per_trial,
        )
        checkpoint = self.folder / CHECKPOINT
        saved = read_checkpoint(checkpoint) if self.resume and checkpoint.exists() else None
        if saved is not None:  # first what sends no command: a bad checkpoint cuts nothing
            self.bullet_name = saved.get("twin_bullet")
            self._restore(saved)
            self._drop_stray_physics()
        if self.resume:  # back to the checkpoint (no checkpoint: start over, log and all)
            StepLog.truncate(self.folder / STEPS, 0 if saved is None else int(saved["records"]))
        else:
            self.folder.mkdir(parents=True)
            self.config.write(self.folder / CONFIG)
        # Only the real robot needs its intent on disk before a command leaves: the twin's
        # checkpoint holds the whole simulator and a resume cuts the log back to it.
        durable = self.config.fsync and self.backend.twin is None
        self.steps_log = StepLog(self.folder / STEPS, fsync=durable)
        self.steps_log.records = len(StepLog.read(self.folder / STEPS))
        if saved is None:
            self.loop.initialise()
            self.loop.begin_trial()
        elif self.backend.restore is None:
            self._meet_the_robot()
        self.config.write(self.folder / CONFIG, robot=self._notes())

    def _notes(self) -> dict[str, Any]:
        """What answered HELLO, and what a warm start carried over."""
        notes = robot_record(self.client)
        return notes if self.warm_start is None else {**notes, "warm_start": self.warm_start}

    def _record(self, record: dict[str, Any]) -> None:
        if self.steps_log is not None:
            self.steps_log.append(record)

    # -- checkpoints ----------------------------------------------------------------------
    def checkpoint(self) -> None:
        """checkpoint.json (and the twin's physics beside it), atomically; the step log's
        records it counts are in the file first."""
        assert self.loop is not None
        assert self.steps_log is not None
        self.steps_log.flush()
        fresh = self.loop.fresh_readings  # the next step's answer, if it needs no SENSE
        data: dict[str, Any] = {
            "records": self.steps_log.records,
            "loop": self.loop.state.state_dict(),
            "learner": self.learner.state_dict(),
            "schedule": self.schedule.state_dict(),
            "client": self.client.state_dict(),
            "vision": self.loop.corrector.vision_state_dict(),
            "readings": None if fresh is None else fresh.as_list(),
        }
        old = self.bullet_name  # the physics file the checkpoint on disk names
        if self.backend.snapshot is not None:
            bullet = self.folder / f"twin-{self.steps_log.records:08d}.bullet"
            started = time.perf_counter()
            data["twin"] = self.backend.snapshot(bullet)
            self.snapshot_wall_s += time.perf_counter() - started
            data["twin_bullet"] = self.bullet_name = bullet.name
        self.checkpoint_sync_s += write_json_atomic(self.folder / CHECKPOINT, data)
        if old and old != data.get("twin_bullet"):
            (self.folder / old).unlink(missing_ok=True)

    def _restore(self, data: dict[str, Any]) -> None:
        assert self.loop is not None
        self.learner.load_state_dict(data["learner"])
        self.schedule.load_state_dict(data["schedule"])
        self.loop.state = LoopState.from_dict(data["loop"])
        self.loop.corrector.load_vision_state_dict(data["vision"])
        self.client.load_state_dict(data["client"])
        if self.backend.restore is not None:
            self.backend.restore(data["twin"], self.folder / data["twin_bullet"])
            readings = data.get("readings")  # the twin stands as it did: they still hold
            self.loop.fresh_readings = None if readings is None else Readings.from_list(readings)
        log.info(
            "resumed at trial %d, %d actions",
            self.loop.state.trial + 1,
            self.loop.state.total_actions,
        )

    def _drop_stray_physics(self) -> None:
        """Physics files the checkpoint does not name: a run killed between writing a new
        one and removing the old (or before the checkpoint named the new) leaves them."""
        for path in self.folder.glob("twin-*.bullet"):
            if path.name != self.bullet_name:
                path.unlink(missing_ok=True)
                log.info("removed %s: the checkpoint does not name it", path.name)

    def _meet_the_robot(self) -> None:
        """The real robot, after a resume, is wherever it is: greet it and bring it to the
        learner's cell (every command in the step log)."""
        assert self.loop is not None
        self.loop.corrector.fresh_look = False
        self.loop.greet()
        self.loop.corrector.bring_to(self.loop.state.cell)
        self.loop.readings = self.client.sense()

    # -- running --------------------------------------------------------------------------
    def run(self, progress: Progress | None = None) -> dict[str, Any]:
        """All trials; returns the summary (also written to summary.json, with the plots)."""
        assert self.loop is not None
        st = self.loop.state
        since = 0
        waited0, vision0, started = self._waited_s(), self._vision_s(), time.perf_counter()
        with quiet_collector(), one_opencv_thread():
            while st.trial < self.config.trials:
                ended = self.loop.step()
                since += 1
                self.session_steps += 1
                if progress is not None:
                    progress(st, self.config.trials)
                if ended or since >= self.config.checkpoint_every:
                    self.checkpoint()
                    since = 0
        self.loop_wall_s += time.perf_counter() - started
        self.loop_waited_s += self._waited_s() - waited0
        self.loop_vision_s += self._vision_s() - vision0
        return self.finish()

    def _vision_s(self) -> float:
        """The host's time so far in the detector."""
        return self.detector.spent_s if self.detector is not None else 0.0

    def _waited_s(self) -> float:
        """Wall time spent waiting on the robot (the twin: simulating it), on the camera (the
        twin: rendering), saving the twin's physics and on the disk's fsyncs."""
        return self.link.waited_s + self.camera.waited_s + self.snapshot_wall_s + self._synced_s()

    def _synced_s(self) -> float:
        """Wall time in fsync: the step log's before commands and the checkpoints'."""
        log_s = self.steps_log.fsync_s if self.steps_log is not None else 0.0
        return log_s + self.checkpoint_sync_s

    def finish(self) -> dict[str, Any]:
        """The learner's greedy path, the summary and the plots."""
        assert self.loop is not None
        st = self.loop.state
        path = final_path(self.learner, self.maze, st)
        summary = run_summary(
            self.config,
            self._notes(),
            self.learner_params,
            st,
            path,
            shortest_path_length(self.maze),
            self.client.stats.as_dict(),
            self._timing(),
        )
        if self.backend.twin is not None:
            summary["true_cell_at_end"] = list(self.backend.twin.world.true_cell() or ())
        write_plots(self.folder, self.maze, summary, st, self.learner)
        write_json_atomic(self.folder / SUMMARY, plain_json(summary), indent=2)
        return summary

    def _timing(self) -> RunTiming:
        twin = self.backend.twin
        ms_per_step = 1e3 / max(self.session_steps, 1)
        return RunTiming(
            wall_s=time.perf_counter() - self.started_wall,
            host_ms_per_step=ms_per_step * (self.loop_wall_s - self.loop_waited_s),
            vision_ms_per_step=ms_per_step * self.loop_vision_s,
            fsync_ms_per_step=ms_per_step * self._synced_s(),
            waited_robot_s=self.link.waited_s,
            waited_camera_s=self.camera.waited_s,
            physics_wall_s=twin.world.physics_wall_s if twin is not None else 0.0,
            render_wall_s=twin.world.render_wall_s if twin is not None else 0.0,
            sim_s=self.backend.link.now_s() if twin is not None else None,
            physics_steps=twin.world.steps if twin is not None else 0,
        )

    def close(self) -> None:
        """Close the log and the backend."""
        if self.steps_log is not None:
            self.steps_log.close()
        self.backend.close()
