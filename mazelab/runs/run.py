"""A run in progress: its steps with checkpoints, the restore from one, the summary and the
plots (`mazelab.runs.opening` opens one)."""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from mazelab.errors import MazelabError
from mazelab.interface.backends import TwinFigures
from mazelab.interface.loop import InterfaceLoop
from mazelab.interface.state import LoopState
from mazelab.interface.timed import TimedDetector
from mazelab.link.results import Readings
from mazelab.maze.graph import shortest_path_length
from mazelab.runs.collector import quiet_collector
from mazelab.runs.folder import CHECKPOINT, SUMMARY, StepLog, write_json_atomic
from mazelab.runs.report import final_path, write_plots
from mazelab.runs.summary import (
    RobotNotes,
    RunSummary,
    RunTiming,
    camera_record,
    plain_json,
    robot_record,
    run_summary,
)
from mazelab.vision.detect_disc import one_opencv_thread

if TYPE_CHECKING:
    from mazelab.runs.opening import RunParts

log = logging.getLogger(__name__)
Progress = Callable[[LoopState, int], None]


class Run:
    """A run opened by `open_run`: its folder and step log, backend, client, learner and loop.

    Args:
        parts: what `make_parts` built from the config (learner, backend, client, ...).
        loop: the interface loop over the parts' client and camera.
        detector: the loop's detector, timed (the host's vision time).
        steps_log: the open step log the loop records into.
    """

    def __init__(
        self, parts: RunParts, loop: InterfaceLoop, detector: TimedDetector, steps_log: StepLog
    ) -> None:
        self.config = parts.config
        self.folder = parts.folder
        self.maze = parts.maze
        self.learner = parts.learner
        self.learner_params = parts.learner_params
        self.schedule = parts.schedule
        self.warm_start = parts.warm_start
        self.backend = parts.backend
        self.link = parts.link
        self.camera = parts.camera
        self.client = parts.client
        self.loop = loop
        self.detector = detector
        self.steps_log = steps_log
        self.started_wall = parts.opened_at_s
        self.session_steps = 0  # steps run by this process (a resumed run counts its own)
        self.loop_wall_s = self.loop_waited_s = 0.0
        self.loop_vision_s = 0.0  # the host's time in the detector during the loop
        self.snapshot_wall_s = 0.0
        self.checkpoint_sync_s = 0.0  # fsyncs of checkpoint.json: waiting on the disk
        self.bullet_name: str | None = None  # the twin's physics file beside the checkpoint
        self.grab_retries_before = 0  # the camera's, before a resume (a checkpoint's count)

    def notes(self) -> RobotNotes:
        """What answered HELLO, and what a warm start carried over."""
        notes = robot_record(self.client)
        if self.warm_start is not None:
            notes["warm_start"] = self.warm_start
        return notes

    # -- checkpoints ----------------------------------------------------------------------
    def checkpoint(self) -> None:
        """checkpoint.json (and the twin's physics beside it), atomically; the step log's
        records it counts are in the file first."""
        self.steps_log.flush()
        fresh = self.loop.fresh_readings  # the next step's answer, if it needs no SENSE
        data: dict[str, Any] = {
            "records": self.steps_log.records,
            "loop": self.loop.state.state_dict(),
            "learner": self.learner.state_dict(),
            "schedule": self.schedule.state_dict(),
            "client": self.client.state_dict(),
            "vision": self.loop.corrector.sight.state_dict(),
            "readings": None if fresh is None else fresh.as_dict(),
            "grab_retries": self.grab_retries(),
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

    def restore(self, data: dict[str, Any]) -> None:
        """Put the learner, the loop, the client and (on the twin) the simulator back as the
        checkpoint `data` holds them; physics files it does not name are removed."""
        self.bullet_name = data.get("twin_bullet")
        self.grab_retries_before = data.get("grab_retries", 0)  # (none before 0.23.0)
        self.learner.load_state_dict(data["learner"])
        self.schedule.load_state_dict(data["schedule"])
        self.loop.state = LoopState.from_dict(data["loop"])
        self.loop.corrector.sight.load_state_dict(data["vision"])
        self.client.load_state_dict(data["client"])
        if self.backend.restore is not None:
            self.backend.restore(data["twin"], self.folder / data["twin_bullet"])
            readings = data.get("readings")  # the twin stands as it did: they still hold
            self.loop.fresh_readings = None if readings is None else Readings.from_dict(readings)
        log.info(
            "resumed at trial %d, %d actions",
            self.loop.state.trial + 1,
            self.loop.state.total_actions,
        )
        self._drop_stray_physics()

    def _drop_stray_physics(self) -> None:
        """Physics files the checkpoint does not name: a run killed between writing a new
        one and removing the old (or before the checkpoint named the new) leaves them."""
        for path in self.folder.glob("twin-*.bullet"):
            if path.name != self.bullet_name:
                path.unlink(missing_ok=True)
                log.info("removed %s: the checkpoint does not name it", path.name)

    def meet_the_robot(self) -> None:
        """The real robot, after a resume, is wherever it is: greet it and bring it to the
        learner's cell (every command in the step log)."""
        self.loop.corrector.sight.moved()
        self.loop.greet()
        self.loop.corrector.bring_to(self.loop.state.cell)
        self.loop.readings = self.client.sense()

    # -- running --------------------------------------------------------------------------
    def run(self, progress: Progress | None = None) -> RunSummary:
        """All trials; returns the summary (also written to summary.json, with the plots)."""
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

    def grab_retries(self) -> int:
        """The lab camera's grabs tried again in the whole run (a dropped frame); 0 on the
        twin."""
        counted = self.backend.grab_retries
        return self.grab_retries_before + (0 if counted is None else counted())

    def _vision_s(self) -> float:
        """The host's time so far in the detector."""
        return self.detector.spent_s

    def _waited_s(self) -> float:
        """Wall time spent waiting on the robot (the twin: simulating it), on the camera (the
        twin: rendering), saving the twin's physics and on the disk's fsyncs."""
        return self.link.waited_s + self.camera.waited_s + self.snapshot_wall_s + self._synced_s()

    def _synced_s(self) -> float:
        """Wall time in fsync: the step log's before commands and the checkpoints'."""
        return self.steps_log.fsync_s + self.checkpoint_sync_s

    def finish(self) -> RunSummary:
        """The learner's greedy path, the summary and the plots."""
        st, figures = self.loop.state, self._twin_figures()
        path = final_path(self.learner, self.maze, st)
        link, timing = self.client.stats.as_dict(), self._timing()
        trim = self.servo_trim()  # after the run's link and timing figures: they leave it out
        summary = run_summary(
            self.config,
            self.notes(),
            self.learner_params,
            st,
            path,
            shortest_path_length(self.maze),
            link,
            timing,
            camera_record(self.loop.corrector.sight.calibration, self.grab_retries()),
            None if figures is None else list(figures.true_cell or ()),
            trim,
        )
        write_plots(self.folder, self.maze, summary, st, self.learner)
        write_json_atomic(self.folder / SUMMARY, plain_json(summary), indent=2)
        return summary

    def servo_trim(self) -> int | None:
        """The servo trim the robot's firmware has learned [per mille of speed], from a
        STATUS at the run's end; None from firmware that reports none, or a robot that does
        not answer (the run's results are kept either way)."""
        try:
            return self.client.status().trim_per_mille
        except MazelabError as error:
            log.warning("servo trim not recorded: STATUS at the run's end failed (%s)", error)
            return None

    def _twin_figures(self) -> TwinFigures | None:
        """The twin's figures so far; None on the real robot."""
        read = self.backend.twin_figures
        return None if read is None else read()

    def _timing(self) -> RunTiming:
        twin = self._twin_figures()
        ms_per_step = 1e3 / max(self.session_steps, 1)
        return RunTiming(
            wall_s=time.perf_counter() - self.started_wall,
            host_ms_per_step=ms_per_step * (self.loop_wall_s - self.loop_waited_s),
            vision_ms_per_step=ms_per_step * self.loop_vision_s,
            fsync_ms_per_step=ms_per_step * self._synced_s(),
            waited_robot_s=self.link.waited_s,
            waited_camera_s=self.camera.waited_s,
            physics_wall_s=0.0 if twin is None else twin.physics_wall_s,
            render_wall_s=0.0 if twin is None else twin.render_wall_s,
            sim_s=None if twin is None else self.backend.link.now_s(),
            physics_steps=0 if twin is None else twin.physics_steps,
        )

    def close(self) -> None:
        """Close the log and the backend."""
        self.steps_log.close()
        self.backend.close()
