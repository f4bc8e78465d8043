"""Surfaces studies: the same records from a local pool and from Ray, rough cubes seen less
often than smooth ones, resume without redoing finished runs, failures reported."""

from __future__ import annotations

import json
import sys
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import pytest
import yaml

from mazelab.errors import ConfigError
from mazelab.study.executors import LocalPool, RayExecutor
from mazelab.study.plan import RunSpec, StudySpec
from mazelab.study.run_study import run_study
from mazelab.study.worker import execute, ir_errors, settle_trial

LEARNER = "env-dyna"  # which learner does not matter here; this one needs the fewest moves
SMALL = StudySpec(
    maze="lab-6x6-6", surfaces=("smooth", "rough"), learners=(LEARNER,), seeds=2, trials=3,
    probe_readings=60,
)  # fmt: skip


def _results(folder: Path) -> dict[str, Any]:
    return {
        p.parent.name: json.loads(p.read_text())["result"]
        for p in sorted((folder / "runs").glob("*/result.json"))
    }


@pytest.mark.slow
def test_local_pool_and_ray_give_identical_runs_and_rough_is_seen_less(tmp_path: Path) -> None:
    local = run_study(SMALL, tmp_path / "local", LocalPool(2))
    ray = pytest.importorskip("ray")
    try:
        run_study(SMALL, tmp_path / "ray", RayExecutor("local", 2))
    finally:
        ray.shutdown()
    a, b = _results(tmp_path / "local"), _results(tmp_path / "ray")
    assert sorted(a) == [f"{s}-{LEARNER}-s{k}" for s in ("rough", "smooth") for k in (0, 1)]
    assert a == b, "the executor changed a run's result"
    smooth = local["groups"][f"smooth/{LEARNER}"]["detection"]["smooth"]
    rough = local["groups"][f"rough/{LEARNER}"]["detection"]["rough"]
    at = smooth["distances_in"].index(2.5)
    assert rough["mean"][at] < smooth["mean"][at] - 0.3, (rough["mean"], smooth["mean"])
    for name in ("runs.csv", "summary.json", "detection.png", "learning.png", "report.md"):
        assert (tmp_path / "local" / name).stat().st_size > 0, name
    assert "IR detection at 2.5 in" in (tmp_path / "local" / "report.md").read_text()


class _Interrupted(LocalPool):
    """Runs `stop_after` specs, then the study is cut off (as by Ctrl-C or a lost node)."""

    def __init__(self, stop_after: int) -> None:
        super().__init__(1)
        self.stop_after = stop_after

    def run(self, specs: Sequence[RunSpec]) -> Iterator[dict[str, Any]]:
        for k, record in enumerate(super().run(specs)):
            yield record
            if k + 1 == self.stop_after:
                raise KeyboardInterrupt


class _Counting(LocalPool):
    def __init__(self) -> None:
        super().__init__(1)
        self.keys: list[str] = []

    def run(self, specs: Sequence[RunSpec]) -> Iterator[dict[str, Any]]:
        self.keys += [s.key for s in specs]
        yield from super().run(specs)


@pytest.mark.slow
def test_an_interrupted_study_resumes_without_redoing_finished_runs(tmp_path: Path) -> None:
    spec = StudySpec(**{**SMALL.as_dict(), "surfaces": ("smooth",), "seeds": 3})
    with pytest.raises(KeyboardInterrupt):
        run_study(spec, tmp_path, _Interrupted(stop_after=2))
    counting = _Counting()
    summary = run_study(spec, tmp_path, counting)
    assert counting.keys == [f"smooth-{LEARNER}-s2"], "only the unfinished run should run again"
    assert summary["resumed_finished"] == 2
    assert summary["runs"] == 3


def test_a_study_folder_holding_another_study_is_refused(tmp_path: Path) -> None:
    (tmp_path / "study.json").write_text(json.dumps({"maze": "dyna-18x12"}))
    with pytest.raises(Exception, match="holds another study"):
        run_study(SMALL, tmp_path, LocalPool(1))


def test_a_failed_run_is_a_record_with_its_error(tmp_path: Path) -> None:
    spec = RunSpec(str(tmp_path), str(tmp_path / "no-such.yaml"), "smooth", "smooth", 1.0,
                   "q", 0, 2)  # fmt: skip
    record = execute(spec)
    assert record["status"] == "failed"
    assert "no-such.yaml" in record["error"]
    assert json.loads((spec.folder / "result.json").read_text())["status"] == "failed"


def test_settle_trial_and_ir_errors_against_the_true_maze() -> None:
    assert settle_trial([40, 13, 12, 12, 12], 12) == 3
    assert settle_trial([40, 12, 13], 12) is None
    assert settle_trial([40, 12], None) is None
    from mazelab.maze.io import load_maze

    maze = load_maze("lab-6x6-6")  # start (5, 0): west and south are borders, north free
    records: list[dict[str, Any]] = [
        {"kind": "intent", "cell": [5, 0], "move": "W"},
        {"kind": "result", "outcome": "BLOCKED"},  # right
        {"kind": "intent", "cell": [5, 0], "move": "N"},
        {"kind": "result", "outcome": "BLOCKED"},  # false positive
        {"kind": "intent", "cell": [5, 0], "move": "S"},
        {"kind": "result", "outcome": "BUMPED"},  # false negative: IR missed the border
    ]
    ir = ir_errors(records, maze)
    assert (ir["false_positives"], ir["false_negatives"]) == (1, 1)
    assert ir["false_positive_rate"] == 1.0
    assert ir["false_negative_rate"] == 0.5


def _record(seed: int, **result: Any) -> dict[str, Any]:
    base = {"total_actions": 50, "corrections": 2, "interventions": 0, "bumps": 1, "touches": 0,
            "timeouts": 3, "settle_trial": 2, "final_path_length": 12,
            "actions_per_trial": [38, 12], "ir": {"false_positive_rate": 0.0,
            "false_negative_rate": 0.1}, "detection": {}}  # fmt: skip
    return {"key": f"smooth-q-s{seed}", "status": "ok", "run_wall_seconds": 1.0,
            "spec": {"setting": "smooth", "learner": "q", "seed": seed},
            "result": {**base, **result}}  # fmt: skip


def test_a_study_counts_the_timeouts_that_arrived_and_leaves_older_records_blank() -> None:
    from mazelab.study.aggregate import flat, group_stats

    older, newer = _record(0), _record(1, timeouts_arrived=3)  # before 0.22.0, and now
    assert flat(older)["timeouts_arrived"] is None, "a 0.21.0 record has no such count"
    assert flat(newer)["timeouts_arrived"] == 3
    stats = group_stats([older, newer])["smooth/q"]
    assert stats["timeouts_arrived"]["n"] == 1, "the mean is over the records that count it"
    assert stats["timeouts_arrived"]["mean"] == 3.0
    assert stats["timeouts"]["n"] == 2


@pytest.mark.slow
def test_a_study_runs_every_run_through_its_camera_profile(tmp_path: Path) -> None:
    spec = StudySpec(**{**SMALL.as_dict(), "surfaces": ("smooth",), "seeds": 1, "trials": 1,
                        "probe_readings": 0, "camera_profile": "webcam"})  # fmt: skip
    summary = run_study(spec, tmp_path, LocalPool(1))
    assert (summary["runs"], summary["failed"]) == (1, 0), summary
    config = yaml.safe_load((tmp_path / "runs" / f"smooth-{LEARNER}-s0" / "run" / "config.yaml")
                            .read_text("utf-8"))  # fmt: skip
    assert config["twin"]["camera_profile"] == "webcam", config
    assert json.loads((tmp_path / "study.json").read_text())["camera_profile"] == "webcam"
    assert "camera `webcam`" in (tmp_path / "report.md").read_text()


def test_the_ideal_camera_is_left_out_of_study_json_as_before_camera_profiles() -> None:
    assert "camera_profile" not in SMALL.as_dict(), "a study from 0.8.1 would not resume"
    with pytest.raises(ConfigError, match="no profile 'nope'"):
        StudySpec(camera_profile="nope")


def test_without_ray_the_ray_executor_is_one_line_naming_the_install(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)  # as after a plain `pip install .`
    with pytest.raises(ConfigError) as caught:
        RayExecutor("local", 1)
    message = str(caught.value)
    assert "\n" not in message, message
    assert "field '--ray'" in message, message
    assert "pip install '.[cluster]'" in message, message
