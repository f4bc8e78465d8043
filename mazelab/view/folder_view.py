"""What the web view shows of a run folder, read from its files only (never written)."""

from __future__ import annotations

import json
import logging
from pathlib import Path
from typing import Any

import numpy as np

from mazelab.errors import ConfigError
from mazelab.link.messages import describe_trim
from mazelab.maze.graph import shortest_path_length
from mazelab.maze.io import load_maze
from mazelab.maze.model import Maze
from mazelab.runs.config import RunConfig
from mazelab.runs.folder import CHECKPOINT, CONFIG, STEPS, SUMMARY
from mazelab.simulation.factory import build_learner
from mazelab.simulation.presets import get_preset

log = logging.getLogger(__name__)


class RunFolderView:
    """One run folder as the page sees it: the maze, the step log by byte offset, the greedy
    moves of the latest checkpoint, the status."""

    def __init__(self, folder: Path) -> None:
        if not (folder / CONFIG).is_file():
            raise ConfigError(
                "RUN_FOLDER", f"{folder} has no {CONFIG}", allowed="a folder `mazelab run` wrote"
            )
        self.folder = folder
        self.config = RunConfig.read(folder / CONFIG)
        self.maze: Maze = load_maze(self.config.maze)
        self._checkpoint_stamp: float | None = None
        self._learner: dict[str, Any] | None = None
        self._link: dict[str, Any] = {}

    # -- the step log -------------------------------------------------------------------------
    def records_since(self, offset: int) -> tuple[list[dict[str, Any]], int]:
        """Complete records after byte `offset` of steps.jsonl, and the offset after them (a
        line still being written waits for the next call)."""
        try:
            with (self.folder / STEPS).open("rb") as handle:
                handle.seek(offset)
                data = handle.read()
        except FileNotFoundError:
            return [], offset
        end = data.rfind(b"\n") + 1
        records = []
        for line in data[:end].splitlines():
            try:
                records.append(json.loads(line))
            except ValueError:
                log.warning("%s: skipped an unreadable record", self.folder / STEPS)
        return records, offset + end

    # -- state ----------------------------------------------------------------------------------
    def finished(self) -> bool:
        """Whether the run wrote its summary."""
        return (self.folder / SUMMARY).is_file()

    def summary(self) -> dict[str, Any] | None:
        """summary.json, once the run has finished."""
        try:
            data: dict[str, Any] = json.loads((self.folder / SUMMARY).read_text("utf-8"))
        except (OSError, ValueError):
            return None
        return data

    def learner_view(self) -> dict[str, Any] | None:
        """The greedy move and its value in every cell, from the latest checkpoint (read again
        only when the checkpoint changed); None before the first checkpoint."""
        path = self.folder / CHECKPOINT
        try:
            stamp = path.stat().st_mtime
        except FileNotFoundError:
            return self._learner
        if stamp != self._checkpoint_stamp:
            try:
                saved = json.loads(path.read_text("utf-8"))
            except (OSError, ValueError):  # being replaced: the next call reads it
                return self._learner
            self._checkpoint_stamp = stamp
            self._learner = self._greedy(saved["learner"])
            self._link = dict(saved.get("client", {}).get("stats", {}))
            self._learner["records"] = int(saved["records"])
        return self._learner

    def link_stats(self) -> dict[str, Any]:
        """The link's statistics: the summary's once finished, else the latest checkpoint's."""
        summary = self.summary()
        if summary is not None:
            return dict(summary.get("link", {}))
        self.learner_view()
        return self._link

    def _greedy(self, learner_state: dict[str, Any]) -> dict[str, Any]:
        config = self.config
        params = get_preset(config.preset).params_for(
            config.learner,
            {k: v for k, v in config.overrides.items() if not k.startswith("epsilon_")},
        )
        learner = build_learner(
            config.learner, self.maze.n_cells, 4, np.random.default_rng(0), params
        )
        learner.load_state_dict(learner_state)
        q = learner.q_table()
        return {
            "action": [int(a) for a in np.argmax(q, axis=1)],
            "value": [round(float(v), 4) for v in np.max(q, axis=1)],
        }

    def snapshot(self) -> dict[str, Any]:
        """Everything but the step log: the maze, the run's settings and status."""
        maze = self.maze
        summary = self.summary()
        return {
            "folder": self.folder.name,
            "maze": {
                "name": maze.name,
                "rows": maze.rows,
                "cols": maze.cols,
                "obstacles": [list(o.cell) for o in maze.obstacles],
                "start": list(maze.start),
                "goals": [list(g) for g in maze.goals],
                "shortest_path": shortest_path_length(maze),
            },
            "run": {
                "learner": self.config.learner,
                "trials": self.config.trials,
                "backend": self.config.backend,
                "seed": self.config.seed,
            },
            "finished": summary is not None,
            "summary": None if summary is None else _summary_view(summary),
            "learner": self.learner_view(),
            "link": self.link_stats(),
        }


def _summary_view(summary: dict[str, Any]) -> dict[str, Any]:
    """What the page shows of a finished run's summary: its greedy path, its actions and wall
    time, and the servo trim its robot reported at the end (None before 0.20.0)."""
    view = {
        k: summary.get(k)
        for k in ("final_path_length", "final_path", "total_actions", "wall_seconds")
    }
    reported = "servo_trim_per_mille" in summary
    view["servo_trim"] = describe_trim(summary["servo_trim_per_mille"]) if reported else None
    return view
