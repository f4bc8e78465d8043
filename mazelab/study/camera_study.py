"""`mazelab study camera`: what a lab camera's flaws cost the vision and the learning.

Per camera profile and seed: a walk of the robot through the profile's camera (right, wrong
and not-found cells) and a twin run seen through it (corrections, whether it ends on a
shortest path, actions); aggregated per profile with 95% intervals into runs.csv,
summary.json and report.md. Finished pieces are kept: an interrupted study resumes.
"""

from __future__ import annotations

import csv
import dataclasses
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from learners.registry import learner_names
from mazelab.errors import ConfigError
from mazelab.maze.io import load_maze
from mazelab.runs.folder import write_json_atomic
from mazelab.stats import (
    count_text,
    mean_ci_record,
    mean_ci_text,
    share_record,
    share_text,
)
from mazelab.study.aggregate import Record
from mazelab.study.camera import RESULT, CameraSpec
from mazelab.study.executors import Executor
from mazelab.study.run_study import Progress, run_planned
from mazelab.study.stopped import OK, count_statuses, is_stopped, stops_and_failures
from mazelab.vision.camera_profile import load_camera_profile


@dataclass(frozen=True)
class CameraStudy:
    """The study's options."""

    maze: str = "lab-15x15"
    profiles: tuple[str, ...] = ("ideal", "webcam", "poor")
    seeds: int = 5
    first_seed: int = 0
    learner: str = "env-dyna"
    trials: int = 10
    walk: int = 200
    preset: str = "lab"

    def __post_init__(self) -> None:
        if self.learner not in learner_names():
            raise ConfigError("--learner", repr(self.learner), allowed=", ".join(learner_names()))
        for profile in self.profiles:
            load_camera_profile(profile)  # an unknown profile fails now, in one line
        load_maze(self.maze)

    def as_dict(self) -> dict[str, Any]:
        """Plain data for study.json."""
        return json.loads(json.dumps(dataclasses.asdict(self)))  # type: ignore[no-any-return]

    def plan(self, folder: Path) -> list[CameraSpec]:
        """One piece of work per profile and seed."""
        return [
            CameraSpec(
                str(folder),
                self.maze,
                profile,
                seed,
                self.learner,
                self.trials,
                self.walk,
                self.preset,
            )
            for profile in self.profiles
            for seed in range(self.first_seed, self.first_seed + self.seeds)
        ]


def run_camera(
    study: CameraStudy,
    folder: Path,
    executor: Executor,
    progress: Progress | None = None,
    retry_failed: bool = False,
) -> dict[str, Any]:
    """Every piece of `study` into `folder`; the report at the end."""
    head, ordered = run_planned(study, folder, RESULT, executor, progress, retry_failed)
    groups = group_by_profile(ordered, study.profiles)
    summary = {
        **head,
        "groups": groups,
    }
    write_runs_csv(ordered, folder / "runs.csv")
    write_json_atomic(folder / "summary.json", summary, indent=2)
    (folder / "report.md").write_text(markdown(study, groups, ordered), encoding="utf-8")
    return summary


def group_by_profile(records: Sequence[Record], profiles: Sequence[str]) -> dict[str, Any]:
    """Per profile: the walk's right / wrong / not-found shares; the runs that finished,
    stopped and failed; corrections and actions of the finished runs; the runs ending on a
    shortest path, of those that finished or stopped (a count, with its Wilson 95% interval;
    the rest mean ± 95% CI over seeds)."""
    groups: dict[str, Any] = {}
    for profile in profiles:
        mine = [r for r in records if r["profile"] == profile]
        ok = [r["result"] for r in mine if r["status"] == OK]
        walks = [_walk(r) for r in mine if _walk(r)]
        moves = [max(1, w["right"] + w["wrong"] + w["not_found"]) for w in walks]
        ended = [bool(r["on_shortest"]) for r in ok] + [False for r in mine if is_stopped(r)]
        groups[profile] = {
            "runs": len(ok),
            **count_statuses(mine),
            **{
                f"walk_{kind}": mean_ci_record(
                    [w[kind] / n for w, n in zip(walks, moves, strict=True)]
                )
                for kind in ("right", "wrong", "not_found")
            },
            "walk_wrong_total": sum(w["wrong"] for w in walks),
            "corrections": mean_ci_record([r["corrections"] for r in ok]),
            "not_seen": mean_ci_record([r["not_seen"] for r in ok]),
            "total_actions": mean_ci_record([r["total_actions"] for r in ok]),
            "on_shortest": share_record(ended),
        }
    return groups


def _walk(record: Record) -> dict[str, Any]:
    """A piece's walk tally (kept when its run stopped or failed too; empty when there is
    none)."""
    walk: dict[str, Any] = record.get("result", {}).get("walk") or record.get("walk") or {}
    return walk


CSV_COLUMNS = ("right", "wrong", "not_found")


def write_runs_csv(records: Sequence[Record], path: Path) -> None:
    """One row per profile and seed (a stopped run's counts up to its stop, and why)."""
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(["profile", "seed", "status", "walk_right", "walk_wrong",
                         "walk_not_found", "corrections", "not_seen", "total_actions",
                         "final_path", "shortest_path", "seconds", "stop"])  # fmt: skip
        for r in records:
            res = r.get("result") or r.get("so_far") or {}
            walk = _walk(r)
            writer.writerow([
                r["profile"], r["seed"], r["status"], *(walk.get(k) for k in CSV_COLUMNS),
                res.get("corrections"), res.get("not_seen"), res.get("total_actions"),
                res.get("final_path"), res.get("shortest_path"), r["seconds"], r.get("stop"),
            ])  # fmt: skip


def _pct(stat: dict[str, Any]) -> str:
    if stat["mean"] is None:
        return "–"
    return mean_ci_text(100 * stat["mean"], 100 * stat["ci95"], stat["n"], "{:.1f}%")


def _runs_text(share: dict[str, Any]) -> str:
    return "–" if share["n"] == 0 else share_text(share["count"], share["n"])


def _num(stat: dict[str, Any]) -> str:
    if stat["mean"] is None:
        return "–"
    return mean_ci_text(stat["mean"], stat["ci95"], stat["n"])


def markdown(study: CameraStudy, groups: dict[str, Any], records: Sequence[Record]) -> str:
    """The report: one row per profile; failures with their errors."""
    lines = [
        f"# Camera study: {study.maze}",
        "",
        f"Per profile, {count_text(study.seeds, 'seed')}: a {study.walk}-move walk of the robot "
        "seen through "
        f"the profile's camera (each move ending up to 1.5 in from a cell centre, any heading), "
        f"then a {study.trials}-trial `{study.learner}` twin run through it; mean ± 95% CI "
        "over the seeds' finished runs (runs on a shortest path: how many of those that "
        "finished or stopped, with the share's Wilson 95% interval). "
        "Not found: below the confidence the loop trusts.",
        "",
        "| profile | runs (stopped, failed) | walk right | walk wrong | walk not found "
        "| corrections | steps unseen | actions | on a shortest path |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for profile, g in groups.items():
        lines.append(
            f"| {profile} | {g['runs']} ({g['stopped']}, {g['failed']}) | "
            f"{_pct(g['walk_right'])} | "
            f"{_pct(g['walk_wrong'])} ({g['walk_wrong_total']} cells) | "
            f"{_pct(g['walk_not_found'])} | {_num(g['corrections'])} | {_num(g['not_seen'])} "
            f"| {_num(g['total_actions'])} | {_runs_text(g['on_shortest'])} |"
        )
    lines += stops_and_failures(records, "Stopped:", "Failed:")
    return "\n".join(lines) + "\n"
