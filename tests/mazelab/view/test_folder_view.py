"""What the view reads of a run folder: the log by offset, the greedy moves, the status."""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

import numpy as np
import pytest

from mazelab.errors import ConfigError
from mazelab.maze.graph import shortest_path_length
from mazelab.maze.io import load_maze
from mazelab.runs.folder import STEPS, SUMMARY
from mazelab.view.folder_view import RunFolderView
from mazelab.view.live import LiveFeed
from mazelab.view.server import QUIET_S, ViewSource
from tests.mazelab.view.conftest import RECORDS, write_folder


def test_records_come_by_offset_and_a_half_written_line_waits(tmp_path: Path) -> None:
    folder = tmp_path / "run"
    write_folder(folder, RECORDS[:2], finished=False)
    view = RunFolderView(folder)
    first, offset = view.records_since(0)
    assert first == RECORDS[:2]
    with (folder / STEPS).open("a", encoding="utf-8") as handle:
        handle.write(json.dumps(RECORDS[2]) + "\n" + json.dumps(RECORDS[3])[:10])
    more, offset2 = view.records_since(offset)
    assert more == [RECORDS[2]], "only the complete line is read"
    with (folder / STEPS).open("a", encoding="utf-8") as handle:
        handle.write(json.dumps(RECORDS[3])[10:] + "\n")
    rest, _ = view.records_since(offset2)
    assert rest == [RECORDS[3]], "the rest of the line completes the record"


def test_greedy_moves_are_the_checkpoint_q_tables_argmax(
    finished_folder: tuple[Path, np.ndarray],
) -> None:
    folder, q = finished_folder
    learner = RunFolderView(folder).learner_view()
    assert learner is not None
    assert learner["action"] == np.argmax(q, axis=1).tolist()
    assert learner["value"] == pytest.approx(np.max(q, axis=1).tolist(), abs=1e-4)


def test_snapshot_names_the_maze_and_the_runs_settings(
    finished_folder: tuple[Path, np.ndarray],
) -> None:
    snap = RunFolderView(finished_folder[0]).snapshot()
    assert snap["maze"]["rows"] == 6
    assert snap["maze"]["shortest_path"] == shortest_path_length(load_maze("lab-6x6-6"))
    assert snap["maze"]["start"] == [5, 0]
    assert [0, 4] in snap["maze"]["obstacles"]
    assert snap["run"]["learner"] == "q"
    assert snap["run"]["trials"] == 2
    assert snap["finished"] is True
    assert snap["link"]["crc_errors"] == 2
    assert snap["summary"]["servo_trim"] is None, "a summary without a trim shows none"


@pytest.mark.parametrize(
    ("trim", "shown"),
    [(24, "servo trim 2.4% (the left servo slowed)"), (-6, "servo trim 0.6% (the right servo "
     "slowed)"), (0, "servo trim 0"), (None, "no servo trim reported")],
)  # fmt: skip
def test_the_snapshot_shows_the_servo_trim_the_summary_holds(
    finished_folder: tuple[Path, np.ndarray], trim: int | None, shown: str
) -> None:
    summary_path = finished_folder[0] / SUMMARY
    summary = json.loads(summary_path.read_text())
    summary_path.write_text(json.dumps({**summary, "servo_trim_per_mille": trim}))
    assert RunFolderView(finished_folder[0]).snapshot()["summary"]["servo_trim"] == shown


def test_a_folder_that_is_not_a_run_is_refused_in_one_line(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"has no config\.yaml"):
        RunFolderView(tmp_path)


def test_status_finished_running_stopped_and_live(tmp_path: Path) -> None:
    done = tmp_path / "done"
    write_folder(done, RECORDS, finished=True)
    assert ViewSource(done).status()["status"] == "finished"
    going = tmp_path / "going"
    write_folder(going, RECORDS, finished=False)
    assert ViewSource(going).status()["status"] == "running"
    old = time.time() - QUIET_S - 5
    os.utime(going / STEPS, (old, old))
    stopped = ViewSource(going).status()
    assert stopped["status"] == "stopped"
    assert f"mazelab run --resume {going}" in stopped["reason"]
    feed = LiveFeed()
    feed.set_status("stopped", "interrupted")
    live = ViewSource(going, feed).status()
    assert (live["status"], live["reason"], live["live"]) == ("stopped", "interrupted", True)
    assert ViewSource(tmp_path / "not-yet").status()["status"] == "starting"
