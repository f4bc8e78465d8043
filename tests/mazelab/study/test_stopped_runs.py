"""A run that stops inside a study is an outcome, counted apart from the runs that finished
and from pieces that broke, with its reason, and not run again on a resume (even with
`--retry-failed`). The stop used here is a lab's: a camera moved so far south that the maze's
north edge leaves its frame, which calibration refuses before the robot moves."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from mazelab.errors import ConfigError
from mazelab.runs.config import RunConfig
from mazelab.runs.settings import TwinSettings
from mazelab.study.camera import CameraSpec, execute_camera
from mazelab.study.camera_study import CameraStudy, group_by_profile, run_camera
from mazelab.study.camera_study import markdown as camera_markdown
from mazelab.study.executors import LocalPool
from mazelab.study.plan import StudySpec
from mazelab.study.run_study import run_study
from mazelab.study.stopped import FAILED, STOPPED, RunStopped, run_or_stop, stopped_fields
from mazelab.study.transfer import execute_transfer
from mazelab.study.transfer_study import TransferStudy, run_transfer

NORTH_EDGE_OUT = "CalibrationError: the grid's north edge is not in view"


@pytest.fixture
def camera_moved_south(tmp_path: Path) -> str:
    """A camera profile 1 m south of the maze's centre: the maze's north edge is out of view."""
    path = tmp_path / "moved-south.yaml"
    path.write_text("name: moved-south\noffset_north_m: -1.0\n", encoding="utf-8")
    return str(path)


def test_the_loops_stop_is_raised_as_a_stop_and_a_bad_setting_stays_an_error(
    tmp_path: Path, camera_moved_south: str
) -> None:
    config = RunConfig(maze="lab-6x6-6", learner="env-dyna", trials=1, seed=0,
                       twin=TwinSettings(camera_profile=camera_moved_south))  # fmt: skip
    with pytest.raises(RunStopped) as caught:
        run_or_stop(tmp_path / "run", config)
    stop = caught.value
    assert stop.reason.startswith(NORTH_EDGE_OUT) and "\n" not in stop.reason, stop.reason  # noqa: PT018
    assert stop.so_far["total_actions"] == 0 and stop.so_far["trials_done"] == 0, stop.so_far  # noqa: PT018
    fields = stopped_fields(stop)
    assert fields["status"] == STOPPED and fields["stop"] == stop.reason, fields  # noqa: PT018
    warm = RunConfig(maze="lab-6x6-6", learner="env-dyna", trials=1, seed=0,
                     init_from=str(tmp_path / "no-such-learner.json"))  # fmt: skip
    with pytest.raises(ConfigError, match="--init-from"):
        run_or_stop(tmp_path / "warm", warm)


def test_a_surfaces_study_counts_a_stopped_run_apart_and_does_not_run_it_again(
    tmp_path: Path, camera_moved_south: str
) -> None:
    spec = StudySpec(maze="lab-6x6-6", surfaces=("smooth",), learners=("env-dyna",), seeds=2,
                     trials=1, probe_readings=0, camera_profile=camera_moved_south)  # fmt: skip
    summary = run_study(spec, tmp_path, LocalPool(1))
    assert (summary["runs"], summary["stopped"], summary["failed"]) == (2, 2, 0), summary
    group = summary["groups"]["smooth/env-dyna"]
    assert (group["stopped"], group["failed"]) == (2, 0), group
    assert all(s.startswith(NORTH_EDGE_OUT) for s in group["stops"]), group["stops"]
    assert group["total_actions"]["n"] == 0, "a stopped run went into the finished runs' means"
    with (tmp_path / "runs.csv").open(encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    assert [r["status"] for r in rows] == [STOPPED, STOPPED], rows
    assert rows[0]["stop"].startswith(NORTH_EDGE_OUT) and rows[0]["total_actions"] == "0", rows  # noqa: PT018
    report = (tmp_path / "report.md").read_text(encoding="utf-8")
    assert "| smooth/env-dyna | 0 (2, 0) |" in report, report
    assert "## Stopped runs" in report and "## Failed runs" not in report, report  # noqa: PT018
    assert "(after 0 actions, 0 trials at the goal): CalibrationError" in report, report
    assert "(no run finished)" in report and "two finished runs" in report, report  # noqa: PT018
    for picture in ("learning.png", "detection.png"):  # drawn, saying no run finished
        assert (tmp_path / picture).read_bytes()[:4] == b"\x89PNG", f"no {picture}"
    results = sorted((tmp_path / "runs").glob("*/result.json"))
    stamps = [p.stat().st_mtime_ns for p in results]
    again = run_study(spec, tmp_path, LocalPool(1), retry_failed=True)
    assert again["resumed_finished"] == 2, "a stopped run was run again on a resume"
    assert [p.stat().st_mtime_ns for p in results] == stamps, "a stopped run's record was rewritten"


def test_a_warm_run_whose_pretraining_stopped_stops_too(
    tmp_path: Path, camera_moved_south: str
) -> None:
    study = TransferStudy(maze="lab-6x6-6", learners=("env-dyna",), moved=(0,), seeds=1,
                          pretrain="twin", pretrain_trials=1, trials=1,
                          camera_profile=camera_moved_south)  # fmt: skip
    summary = run_transfer(study, tmp_path, LocalPool(1, execute_transfer))
    assert (summary["runs"], summary["stopped"], summary["failed"]) == (3, 3, 0), summary
    warm = json.loads((tmp_path / "runs" / "env-dyna-k0-seed0-warm" / "result.json").read_text())
    assert warm["stop"].startswith(f"its pretraining stopped ({NORTH_EDGE_OUT}"), warm
    assert not (tmp_path / "runs" / "env-dyna-k0-seed0-warm" / "run").exists(), (
        "a warm run started from a pretraining that stopped"
    )
    report = (tmp_path / "report.md").read_text(encoding="utf-8")
    assert "Stopped (left out of the figures above):" in report, report
    assert "- env-dyna-k0-seed0-cold (after 0 actions" in report, report


def test_the_camera_study_counts_a_stopped_run_apart_and_keeps_its_walk(tmp_path: Path) -> None:
    walk = {"right": 19, "wrong": 0, "not_found": 1}
    stop = RunStopped("CorrectionError: the robot cannot be brought to [2, 3]",
                      {"total_actions": 40, "trials_done": 1, "corrections": 5})  # fmt: skip
    finished = {
        "walk": walk, "total_actions": 120, "final_path": 10, "shortest_path": 10,
        "on_shortest": True, "settled_trial": 2, "corrections": 3, "not_seen": 0,
    }  # fmt: skip
    records = [
        {"key": "webcam-seed0", "profile": "webcam", "seed": 0, "seconds": 1.0, "status": "ok",
         "result": finished},
        {"key": "webcam-seed1", "profile": "webcam", "seed": 1, "seconds": 1.0, "walk": walk,
         **stopped_fields(stop)},
        {"key": "webcam-seed2", "profile": "webcam", "seed": 2, "seconds": 1.0,
         "status": FAILED, "error": "RuntimeError: broke"},
    ]  # fmt: skip
    groups = group_by_profile(records, ("webcam",))
    g = groups["webcam"]
    assert (g["runs"], g["stopped"], g["failed"]) == (1, 1, 1), g
    assert g["walk_right"]["n"] == 2, "the stopped run's walk was not counted"
    assert g["corrections"]["n"] == 1, "a stopped run went into the finished runs' corrections"
    assert (g["on_shortest"]["count"], g["on_shortest"]["n"]) == (1, 2), g["on_shortest"]
    study = CameraStudy(maze="lab-6x6-6", profiles=("webcam",), seeds=3)
    text = camera_markdown(study, groups, records)
    assert "| webcam | 1 (1, 1) |" in text, text
    assert "- webcam-seed1 (after 40 actions, 1 trial at the goal): CorrectionError" in text, text
    assert "- webcam-seed2: RuntimeError: broke" in text, text
    assert CameraSpec(str(tmp_path), "lab-6x6-6", "webcam", 1).key == "webcam-seed1"


def test_a_camera_profile_that_cannot_see_the_grid_is_a_stop_not_a_failure(
    tmp_path: Path,
) -> None:
    """`poor` on a 6x6 maze: too few pixels a cell to place the grid, so calibration refuses
    before the walk. The piece stops with that reason (no walk, no run) and is not run again
    with `--retry-failed`."""
    study = CameraStudy(maze="lab-6x6-6", profiles=("poor",), seeds=1, trials=1, walk=5)
    summary = run_camera(study, tmp_path, LocalPool(1, execute_camera))
    assert (summary["stopped"], summary["failed"]) == (1, 0), summary
    record = json.loads((tmp_path / "runs" / "poor-seed0" / "result.json").read_text())
    assert record["status"] == STOPPED and record["stop"].startswith("CalibrationError: "), record  # noqa: PT018
    assert "walk" not in record and not (tmp_path / "runs" / "poor-seed0" / "run").exists()  # noqa: PT018
    stamp = (tmp_path / "runs" / "poor-seed0" / "result.json").stat().st_mtime_ns
    run_camera(study, tmp_path, LocalPool(1, execute_camera), retry_failed=True)
    assert (tmp_path / "runs" / "poor-seed0" / "result.json").stat().st_mtime_ns == stamp
