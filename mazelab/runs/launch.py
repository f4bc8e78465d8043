"""Starting a run in a new folder and resuming one from its folder."""

from __future__ import annotations

import dataclasses
import shutil
from pathlib import Path

from mazelab.errors import ConfigError
from mazelab.runs.config import RunConfig
from mazelab.runs.folder import CHECKPOINT, CONFIG, SUMMARY, fresh_folder
from mazelab.runs.opening import open_run
from mazelab.runs.run import Progress
from mazelab.runs.settings import LabSettings
from mazelab.runs.summary import RunSummary, read_summary
from mazelab.view.live import LiveFeed


def start_run(
    config: RunConfig,
    out: Path | None,
    progress: Progress | None = None,
    feed: LiveFeed | None = None,
) -> tuple[Path, RunSummary]:
    """A new run; the folder appears only once the robot and camera are up and the robot
    stands on the start cell, and then stays, whatever stops the run: its step log says what
    happened (without a checkpoint yet, a resume starts the run over)."""
    folder = fresh_folder(out, Path("runs"), config.name or f"{config.maze}-{config.learner}")
    if folder.exists():
        folder.rmdir()
    try:
        run = open_run(config, folder, feed=feed)
    except BaseException:
        if folder.exists():
            shutil.rmtree(folder)  # a run that never began leaves no folder
        raise
    try:
        summary = run.run(progress)
    finally:
        run.close()
    return folder, summary


def resume_run(
    folder: Path,
    progress: Progress | None = None,
    feed: LiveFeed | None = None,
    *,
    port: str | None = None,
    camera: str | None = None,
    ask_for_help: bool = False,
) -> RunSummary:
    """Continue a run from its checkpoint (from the start if it has none); a lab run's robot
    on another `port`, or its camera as another `camera`, if given, and the person at the
    terminal asked for a hand from now on with `ask_for_help` (config.yaml then says so)."""
    if not (folder / CONFIG).exists():
        raise ConfigError("--resume", f"{folder} has no {CONFIG}", allowed="a run folder")
    if (folder / SUMMARY).exists():
        raise ConfigError("--resume", f"{folder} is already complete ({SUMMARY} exists)")
    config = relocated(
        RunConfig.read(folder / CONFIG), port=port, camera=camera, ask_for_help=ask_for_help
    )
    run = open_run(config, folder, resume=True, feed=feed)
    try:
        return run.run(progress)
    finally:
        run.close()


def relocated(
    config: RunConfig, *, port: str | None, camera: str | None, ask_for_help: bool = False
) -> RunConfig:
    """`config` with the lab robot's serial port and the lab's camera where they are now (a
    USB adapter plugged in again comes back as another device), those given only, and with
    the person at the terminal as its hand if `ask_for_help`. Where the robot and camera are
    found is no setting of the run's: its results do not depend on it; who sets a stuck
    robot right decides only whether a run goes on where it would have stopped."""
    given: dict[str, str] = {
        name: value for name, value in (("port", port), ("camera", camera)) if value
    }
    if ask_for_help:
        given["ask-for-help"] = "yes"
    if not given:
        return config
    if config.backend != "real":
        raise ConfigError(
            "--" + next(iter(given)),
            f"given with --resume of a --backend {config.backend} run",
            allowed="--port, --camera and --ask-for-help for a run of --backend real",
        )
    lab = LabSettings(
        port=given.get("port", config.lab.port),
        camera=given.get("camera", config.lab.camera),
        ask_for_help=ask_for_help or config.lab.ask_for_help,
    )
    return dataclasses.replace(config, lab=lab)


def run_or_resume(folder: Path, config: RunConfig) -> RunSummary:
    """A finished run's summary, or the run of `config` in `folder` carried to its end:
    resumed from its checkpoint, or started (again, when it was cut short before its first
    checkpoint: the same seed takes the same steps)."""
    if (folder / SUMMARY).exists():
        return read_summary(folder / SUMMARY)
    if (folder / CHECKPOINT).exists() and (folder / CONFIG).exists():
        return resume_run(folder)
    if folder.exists():
        shutil.rmtree(folder)
    folder.parent.mkdir(parents=True, exist_ok=True)
    return start_run(config, folder)[1]
