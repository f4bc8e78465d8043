"""Starting a run in a new folder and resuming one from its folder."""

from __future__ import annotations

import shutil
from pathlib import Path

from mazelab.errors import ConfigError
from mazelab.runs.config import RunConfig
from mazelab.runs.folder import CONFIG, SUMMARY, fresh_folder
from mazelab.runs.opening import open_run
from mazelab.runs.run import Progress
from mazelab.runs.summary import RunSummary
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
    folder: Path, progress: Progress | None = None, feed: LiveFeed | None = None
) -> RunSummary:
    """Continue a run from its checkpoint (from the start if it has none)."""
    if not (folder / CONFIG).exists():
        raise ConfigError("--resume", f"{folder} has no {CONFIG}", allowed="a run folder")
    if (folder / SUMMARY).exists():
        raise ConfigError("--resume", f"{folder} is already complete ({SUMMARY} exists)")
    run = open_run(RunConfig.read(folder / CONFIG), folder, resume=True, feed=feed)
    try:
        return run.run(progress)
    finally:
        run.close()
