"""The camera study: a small one on the twin — the walk's tally, the run seen through each
profile, the report — that resumes without redoing finished pieces; bad options refused."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from mazelab.errors import ConfigError
from mazelab.study.camera import execute_camera
from mazelab.study.camera_study import CameraStudy, run_camera
from mazelab.study.executors import LocalPool


def test_an_unknown_profile_or_learner_is_refused() -> None:
    with pytest.raises(ConfigError, match="camera_profile"):
        CameraStudy(profiles=("ideal", "pinhole-deluxe"))
    with pytest.raises(ConfigError, match="--learner"):
        CameraStudy(learner="sarsa-9000")


@pytest.mark.slow
def test_a_small_camera_study_tallies_every_look_and_resumes(tmp_path: Path) -> None:
    study = CameraStudy(maze="lab-6x6-6", profiles=("ideal", "webcam"), seeds=1, trials=3,
                        walk=25)  # fmt: skip
    summary = run_camera(study, tmp_path, LocalPool(1, execute_camera))
    assert summary["failed"] == 0, summary
    for profile in ("ideal", "webcam"):
        record = json.loads((tmp_path / "runs" / f"{profile}-seed0" / "result.json").read_text())
        walk = record["result"]["walk"]
        assert walk["right"] + walk["wrong"] + walk["not_found"] == 25, walk
        assert walk["wrong"] == 0, f"{profile}: wrong cells trusted in the walk"
        assert record["result"]["on_shortest"], f"{profile}: the run did not end on a shortest path"
        assert summary["groups"][profile]["walk_right"]["n"] == 1
        on_shortest = summary["groups"][profile]["on_shortest"]
        assert on_shortest == {"count": 1, "n": 1, "ci95": [0.2065, 1.0]}, on_shortest
    report = (tmp_path / "report.md").read_text(encoding="utf-8")
    assert "| ideal |" in report and "| webcam |" in report  # noqa: PT018
    assert report.count("| 1 of 1 (21–100%) |") == 2, report
    stamp = (tmp_path / "runs" / "webcam-seed0" / "result.json").stat().st_mtime_ns
    again = run_camera(study, tmp_path, LocalPool(1, execute_camera))
    assert again["groups"] == summary["groups"]
    assert (tmp_path / "runs" / "webcam-seed0" / "result.json").stat().st_mtime_ns == stamp
