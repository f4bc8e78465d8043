"""The transfer study: its plan, its statistics, and a small study on the twin that resumes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from mazelab.cli.lists import list_items
from mazelab.cli.main import build_parser
from mazelab.errors import ConfigError
from mazelab.study.executors import LocalPool
from mazelab.study.transfer import execute_transfer, moved_maze, settled_trial, twin_run_config
from mazelab.study.transfer_study import TransferStudy, group_transfer, run_transfer


def test_settled_is_the_first_trial_from_which_every_trial_is_near_shortest() -> None:
    assert settled_trial([90, 20, 13, 40, 12, 14], 12) == 5
    assert settled_trial([12, 12, 12], 12) == 1
    assert settled_trial([12, 40], 12) is None


def test_the_plan_pretrains_once_per_learner_and_seed_and_pairs_warm_with_cold(
    tmp_path: Path,
) -> None:
    study = TransferStudy(maze="lab-6x6-6", learners=("q", "dyna"), moved=(0, 2), seeds=3)
    pre, runs = study.plan(tmp_path)
    assert len(pre) == 2 * 3
    assert len(runs) == 2 * 2 * 3 * 2
    assert len({r.key for r in runs}) == len(runs)
    warm = next(r for r in runs if r.mode == "warm")
    assert warm.source().parent == next(p for p in pre if p.learner == warm.learner
                                        and p.seed == warm.seed).folder  # fmt: skip


def test_every_twin_run_of_the_plan_goes_through_the_studys_camera(tmp_path: Path) -> None:
    study = TransferStudy(maze="lab-6x6-6", learners=("q",), moved=(2,), seeds=1,
                          pretrain="twin", camera_profile="webcam")  # fmt: skip
    pre, runs = study.plan(tmp_path)
    assert {s.camera_profile for s in pre + runs} == {"webcam"}
    for run in runs:
        config = twin_run_config(run)
        assert config.twin.camera_profile == "webcam", f"{run.key}: {config.twin.camera_profile}"
        assert config.maze == str(moved_maze(run)), run.key
    assert study.as_dict()["camera_profile"] == "webcam"
    ideal = TransferStudy(maze="lab-6x6-6", learners=("q",), moved=(2,))
    assert "camera_profile" not in ideal.as_dict(), "a study from 0.8.1 would not resume"


def test_bad_options_are_one_line_errors() -> None:
    with pytest.raises(ConfigError, match="--moved"):
        TransferStudy(maze="lab-6x6-6", learners=("q",), moved=(0, 99))
    with pytest.raises(ConfigError, match="--pretrain"):
        TransferStudy(maze="lab-6x6-6", learners=("q",), pretrain="moon")
    with pytest.raises(ConfigError, match="--learners"):
        TransferStudy(maze="lab-6x6-6", learners=("nope",))
    with pytest.raises(ConfigError, match="no profile 'nope'"):
        TransferStudy(maze="lab-6x6-6", learners=("q",), moved=(2,), camera_profile="nope")


def test_savings_are_paired_by_seed() -> None:
    def rec(seed: int, mode: str, actions: int) -> dict[str, object]:
        result = {"total_actions": actions, "settled_trial": 2, "corrections": 0,
                  "refused_moves": 1}  # fmt: skip
        return {"key": f"{seed}{mode}", "status": "ok", "learner": "q", "moved": 0,
                "seed": seed, "mode": mode, "result": result}  # fmt: skip

    records = [rec(0, "warm", 50), rec(0, "cold", 100), rec(1, "warm", 30), rec(1, "cold", 60)]
    group = group_transfer(records)["q k=0"]
    assert group["saved"]["mean"] == pytest.approx(0.5)
    assert group["warm"]["total_actions"]["mean"] == 40
    assert group["cold"]["settled_share"] == 1.0


@pytest.mark.slow
def test_a_small_study_on_the_twin_saves_actions_and_resumes(tmp_path: Path) -> None:
    study = TransferStudy(maze="lab-6x6-6", learners=("q",), moved=(0, 1), seeds=1,
                          trials=3, pretrain_trials=25)  # fmt: skip
    summary = run_transfer(study, tmp_path, LocalPool(1, execute_transfer))
    assert summary["failed"] == 0
    groups = summary["groups"]
    assert groups["q k=0"]["saved"]["mean"] > 0.5, groups["q k=0"]
    assert (tmp_path / "mazes" / "k1-seed0.yaml").exists()
    for name in ("runs.csv", "summary.json", "transfer.png", "report.md"):
        assert (tmp_path / name).stat().st_size > 0, name
    results = sorted(tmp_path.glob("runs/*/result.json"))
    stamps = [p.stat().st_mtime_ns for p in results]
    again = run_transfer(study, tmp_path, LocalPool(1, execute_transfer))
    assert [p.stat().st_mtime_ns for p in results] == stamps, "finished runs were rerun"
    assert again["groups"] == groups
    other = TransferStudy(maze="lab-6x6-6", learners=("q",), moved=(0,), seeds=1, trials=3)
    with pytest.raises(ConfigError, match="holds another study"):
        run_transfer(other, tmp_path, LocalPool(1, execute_transfer))
    record = json.loads(results[0].read_text())
    assert record["status"] == "ok"


def test_the_cli_defaults_make_a_valid_study_on_the_default_maze() -> None:
    """`mazelab study transfer --out X` as it stands: its default --moved fits its default
    maze (lab-6x6-6 has 6 obstacles; 0.8's default 0,2,5,10 was refused)."""
    args = build_parser().parse_args(["study", "transfer", "--out", "x"])
    study = TransferStudy(
        maze=args.maze, learners=("q",), moved=tuple(int(v) for v in list_items(args.moved))
    )
    assert study.moved == (0, 2, 5)
    assert TransferStudy(maze=args.maze, learners=("q",)).moved == study.moved
