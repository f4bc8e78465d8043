"""One lab run on the twin (lab-6x6-6, 25 trials), made once for every worker, and what it
must have done: converge on the grid run's actions, keep OpenCV on one thread, write every
file of its folder, and ask for readings only when its robot moved since the last reply."""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import cv2
import pytest
import yaml

from mazelab.interface.records import RecordKind
from mazelab.maze.graph import shortest_path_length
from mazelab.maze.io import load_maze
from mazelab.runs.config import RunConfig
from mazelab.runs.folder import StepLog
from mazelab.runs.launch import start_run
from mazelab.simulation.simulate import SimulationConfig, run_one

pytestmark = pytest.mark.slow
CONFIG = RunConfig(maze="lab-6x6-6", trials=25, seed=0)


@dataclass(frozen=True)
class LabRun:
    """The run's folder, its summary and step log, and OpenCV's thread counts around it."""

    folder: Path
    summary: dict[str, Any]
    records: list[dict[str, Any]]
    threads_before: int
    threads_in_loop: list[int]
    threads_after: int


@contextlib.contextmanager
def _locked(path: Path) -> Iterator[None]:
    """Hold an exclusive lock on `path` (the test workers share one run)."""
    with path.open("w") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        yield


@pytest.fixture(scope="session")
def lab_run(tmp_path_factory: pytest.TempPathFactory) -> LabRun:
    shared = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        shared = shared.parent  # this session's, shared by its workers
    folder, notes = shared / "lab-run", shared / "lab-run-threads.json"
    with _locked(shared / "lab-run.lock"):
        if not notes.exists():
            before, in_loop = cv2.getNumThreads(), set()
            start_run(CONFIG, folder, lambda *_: in_loop.add(cv2.getNumThreads()))
            notes.write_text(json.dumps([before, sorted(in_loop), cv2.getNumThreads()]))
    before, in_loop, after = json.loads(notes.read_text())
    summary = json.loads((folder / "summary.json").read_text())
    return LabRun(folder, summary, StepLog.read(folder / "steps.jsonl"), before, in_loop, after)


def test_it_converges_on_exactly_the_grid_runs_actions(lab_run: LabRun) -> None:
    summary = lab_run.summary
    shortest = shortest_path_length(load_maze(CONFIG.maze))
    assert summary["final_path_length"] == shortest, summary["final_path"]
    assert summary["actions_per_trial"][-3:] == [shortest] * 3
    assert summary["corrections"] == summary["gave_up"] == summary["timeouts"] == 0
    grid = SimulationConfig(maze=CONFIG.maze, learners=("q",), seeds=1, trials=25, preset="lab")
    assert summary["actions_per_trial"] == run_one(grid, "q", 0).steps_per_trial, (
        "with no corrections the twin run must take exactly the grid run's actions"
    )


def test_opencv_stays_on_one_thread_in_the_loop_and_is_left_as_found(lab_run: LabRun) -> None:
    # changing the count at every look rebuilt OpenCV's thread pool each time
    assert lab_run.threads_in_loop == [1], f"OpenCV threads in the loop: {lab_run.threads_in_loop}"
    assert lab_run.threads_after == lab_run.threads_before


def test_its_config_reads_back_and_names_the_c_firmware_that_answered(lab_run: LabRun) -> None:
    assert RunConfig.read(lab_run.folder / "config.yaml") == CONFIG
    recorded = yaml.safe_load((lab_run.folder / "config.yaml").read_text())
    assert (recorded["firmware"], lab_run.summary["firmware"]) == ("c", "c"), "the C core runs"
    assert lab_run.summary["firmware_name"] == recorded["firmware_name"] == "mazefw-c8-T"


def test_the_step_log_opens_before_hello_and_logs_each_step_twice(lab_run: LabRun) -> None:
    records = lab_run.records
    kinds = [r["kind"] for r in records[:2]]
    assert kinds == [RecordKind.HELLO, RecordKind.HELLO_RESULT], "the log opens before HELLO"
    intents = [r for r in records if r["kind"] == RecordKind.INTENT]
    results = [r for r in records if r["kind"] == RecordKind.RESULT]
    assert len(intents) == len(results) == lab_run.summary["total_actions"]
    assert [r["step"] for r in intents[:3]] == [1, 2, 3]


def _steps_moved_after(records: list[dict[str, Any]]) -> int:
    """Learning steps not ending a trial whose move was followed by another command before
    the step's result (a recentre or a correction while the camera checked it)."""
    count, moved = 0, False
    for record in records:
        if record["kind"] == RecordKind.INTENT:
            moved = False
        elif record["kind"] in (RecordKind.CORRECTION, RecordKind.RECENTRE):
            moved = True
        elif record["kind"] == RecordKind.RESULT:
            count += moved and record["reward"] == 0
    return count


def test_a_sense_goes_out_only_when_the_robot_moved_since_the_last_reply(
    lab_run: LabRun,
) -> None:
    # a MOVE's reply answers the next step's query: a SENSE goes out at the start (the robot
    # left where it stood), after each return to the start and after a step whose move was
    # followed by other commands; and a recentre with no seen way asks the IR for one
    summary, records = lab_run.summary, lab_run.records
    drives = (RecordKind.INTENT, RecordKind.CORRECTION, RecordKind.RECENTRE, RecordKind.RETURN)
    moves = sum(r["kind"] in drives for r in records)
    link = summary["link"]
    senses = link["frames_sent"] - link["retries"] - 1 - moves  # less the HELLO
    ways_asked = sum(r["kind"] == RecordKind.RECENTRE_NEEDED and "ir_way" in r for r in records)
    expected = 1 + len(summary["actions_per_trial"]) + _steps_moved_after(records) + ways_asked
    assert senses == expected, f"{senses} SENSE commands, {expected} needed"


def test_the_checkpoint_and_summary_json_agree_with_the_summary(lab_run: LabRun) -> None:
    checkpoint = json.loads((lab_run.folder / "checkpoint.json").read_text())
    assert checkpoint["loop"]["total_actions"] == lab_run.summary["total_actions"]
    for key in (
        "trials", "actions_per_trial", "total_actions", "final_path_length", "shortest_path",
        "corrections", "bumps", "link", "timing", "wall_seconds",
    ):  # fmt: skip
        assert key in lab_run.summary, key
    assert {"frames", "retries", "crc_errors"} <= set(lab_run.summary["link"])
    phases = set(lab_run.summary["timing"]["sim_s_per_step"])
    assert {"sense", "vision", "learner", "link", "motion"} <= phases, phases


def test_the_hosts_time_holds_its_vision_and_leaves_the_disks_waits_out(lab_run: LabRun) -> None:
    summary = lab_run.summary
    steps = sum(r["kind"] == RecordKind.INTENT for r in lab_run.records)
    assert summary["fsync_ms_per_step"] > 0, "checkpoints are fsynced, and that is measured"
    assert 0 < summary["host_ms_per_step"] < 1e3 * summary["wall_seconds"] / steps
    assert 0 < summary["vision_ms_per_step"] < summary["host_ms_per_step"], (
        "finding the robot in the frames is part of the host's own time"
    )


def test_a_moves_wall_time_is_split_between_link_and_motion_as_its_robot_time(
    lab_run: LabRun,
) -> None:
    # the twin steps its physics through a command's airtime as through the motion, so the
    # wall seconds of a move part as its robot seconds do (until 0.24.0 all went to motion)
    sim = lab_run.summary["timing"]["sim_s_per_step"]
    wall = lab_run.summary["timing"]["wall_s_per_step"]
    assert sim["link"] > 0, f"no airtime counted in the robot's time: {sim}"
    assert wall["link"] > 0, f"no airtime counted in the wall time: {wall}"
    sim_share = sim["link"] / (sim["link"] + sim["motion"])
    wall_share = wall["link"] / (wall["link"] + wall["motion"])
    assert 0.5 < wall_share / sim_share < 2, (
        f"the link's share of a move: {wall_share:.3f} of its wall time, {sim_share:.3f} of "
        "its robot time"
    )


@pytest.mark.parametrize("plot", ["actions.png", "path.png", "timing.png"])
def test_each_plot_is_an_image(lab_run: LabRun, plot: str) -> None:
    image = cv2.imread(str(lab_run.folder / plot))
    assert image is not None, f"{plot} does not read as an image"
    assert image.shape[0] > 100, f"{plot} is {image.shape[0]} px high"
