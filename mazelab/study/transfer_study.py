"""`mazelab study transfer`: what pretraining buys a robot run, per learner and moved obstacles.

Plans the pretrainings and the warm and cold twin runs, runs them on an executor (finished
ones are kept: an interrupted study resumes), and writes runs.csv, summary.json,
transfer.png and report.md.
"""

from __future__ import annotations

import csv
import dataclasses
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from learners.registry import learner_names
from mazelab.errors import ConfigError
from mazelab.maze.io import load_maze
from mazelab.runs.folder import write_json_atomic
from mazelab.stats import count_text, mean_ci_record, mean_ci_text
from mazelab.study.aggregate import Record
from mazelab.study.executors import Executor
from mazelab.study.plan import without_ideal_camera
from mazelab.study.run_study import Progress, claim_folder, run_pieces
from mazelab.study.stopped import OK, count_statuses, stops_and_failures
from mazelab.study.transfer import PRETRAIN_PLACES, RESULT, TransferSpec
from mazelab.vision.camera_profile import load_camera_profile

METRICS = ("total_actions", "settled_trial", "corrections", "refused_moves")


@dataclass(frozen=True)
class TransferStudy:
    """The study's options."""

    maze: str
    learners: tuple[str, ...]
    moved: tuple[int, ...] = (0, 2, 5)
    pretrain: str = "grid"
    pretrain_trials: int = 25
    trials: int = 25
    seeds: int = 10
    first_seed: int = 0
    preset: str = "lab"
    camera_profile: str = "ideal"  # the twin camera of every twin run

    def __post_init__(self) -> None:
        unknown = [name for name in self.learners if name not in learner_names()]
        if unknown:
            raise ConfigError(
                "--learners", f"unknown {unknown[0]!r}", allowed=", ".join(learner_names())
            )
        if self.pretrain not in PRETRAIN_PLACES:
            raise ConfigError("--pretrain", self.pretrain, allowed=", ".join(PRETRAIN_PLACES))
        obstacles = len(load_maze(self.maze).obstacles)
        if any(not 0 <= k <= obstacles for k in self.moved):
            raise ConfigError("--moved", f"{list(self.moved)}", allowed=f"0 to {obstacles}")
        load_camera_profile(self.camera_profile)  # an unknown one fails here, not in a worker

    def as_dict(self) -> dict[str, Any]:
        """Plain data for study.json."""
        return without_ideal_camera(json.loads(json.dumps(dataclasses.asdict(self))))

    def plan(self, folder: Path) -> tuple[list[TransferSpec], list[TransferSpec]]:
        """The pretrainings, then the twin runs (warm and cold per learner, k and seed)."""
        common = {
            "study_dir": str(folder), "maze": self.maze, "pretrain": self.pretrain,
            "pretrain_trials": self.pretrain_trials, "trials": self.trials,
            "preset": self.preset, "camera_profile": self.camera_profile,
        }  # fmt: skip
        seeds = range(self.first_seed, self.first_seed + self.seeds)
        pre = [TransferSpec(**common, learner=name, seed=s, mode="pretrain")  # type: ignore[arg-type]
               for name in self.learners for s in seeds]  # fmt: skip
        runs = [
            TransferSpec(**common, learner=name, seed=s, mode=mode, moved=k)  # type: ignore[arg-type]
            for name in self.learners for k in self.moved for s in seeds
            for mode in ("warm", "cold")
        ]  # fmt: skip
        return pre, runs


def run_transfer(
    study: TransferStudy,
    folder: Path,
    executor: Executor,
    progress: Progress | None = None,
    retry_failed: bool = False,
) -> dict[str, Any]:
    """Every pretraining and run of `study` into `folder`; the report at the end."""
    claim_folder(folder, study.as_dict())
    pre, runs = study.plan(folder)
    records: dict[str, Record] = {}
    total = len(pre) + len(runs)
    for phase in (pre, runs):
        run_pieces(phase, RESULT, executor, records, total, progress, retry_failed)
    ordered = [records[s.key] for s in runs]
    groups = group_transfer(ordered)
    summary = {
        "study": {**study.as_dict(), "executor": executor.name},
        "runs": total,
        **count_statuses(records.values()),
        "groups": groups,
    }
    write_runs_csv(ordered, folder / "runs.csv")
    write_json_atomic(folder / "summary.json", summary, indent=2)
    plot_transfer(groups, study, folder / "transfer.png")
    pieces = [records[s.key] for s in (*pre, *runs)]
    (folder / "report.md").write_text(markdown(study, groups, pieces), encoding="utf-8")
    return summary


CSV_RESULT = ("total_actions", "settled_trial", "final_path", "shortest_path", "corrections",
              "refused_moves", "collisions")  # fmt: skip


def write_runs_csv(records: Sequence[Record], path: Path) -> None:
    """One row per twin run: what it was and what it did (a stopped run's counts up to its
    stop, and why)."""
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        head = ["learner", "moved", "seed", "mode", "status", *CSV_RESULT, "seconds", "stop"]
        writer.writerow(head)
        for r in records:
            result = r.get("result") or r.get("so_far") or {}
            row = [r["learner"], r["moved"], r["seed"], r["mode"], r["status"]]
            row += [result.get(k) for k in CSV_RESULT]
            writer.writerow([*row, r["seconds"], r.get("stop")])


def group_transfer(records: Sequence[Record]) -> dict[str, Any]:
    """Per learner and k: each metric warm and cold (mean ± 95% CI), and the share of actions
    saved, per seed (1 − warm / cold, paired by seed) with its CI."""
    ok = [r for r in records if r["status"] == OK]
    groups: dict[str, Any] = {}
    for learner in dict.fromkeys(r["learner"] for r in ok):
        for k in sorted({r["moved"] for r in ok if r["learner"] == learner}):
            mine = [r for r in ok if r["learner"] == learner and r["moved"] == k]
            by_mode = {m: {r["seed"]: r["result"] for r in mine if r["mode"] == m}
                       for m in ("warm", "cold")}  # fmt: skip
            group: dict[str, Any] = {}
            for mode, results in by_mode.items():
                group[mode] = {}
                for metric in METRICS:
                    values = [v[metric] for v in results.values() if v[metric] is not None]
                    group[mode][metric] = mean_ci_record(values, 3)
                settled = [v["settled_trial"] is not None for v in results.values()]
                group[mode]["settled_share"] = sum(settled) / max(len(settled), 1)
            seeds = sorted(set(by_mode["warm"]) & set(by_mode["cold"]))
            group["saved"] = mean_ci_record([
                1 - by_mode["warm"][s]["total_actions"] / by_mode["cold"][s]["total_actions"]
                for s in seeds
            ], 3)  # fmt: skip
            groups[f"{learner} k={k}"] = {"learner": learner, "moved": k, **group}
    return groups


def plot_transfer(groups: dict[str, Any], study: TransferStudy, path: Path) -> Path:
    """Share of actions saved against obstacles moved, one line per learner, 95% CIs."""
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for learner in study.learners:
        mine = [g for g in groups.values() if g["learner"] == learner and g["saved"]["n"]]
        ks = [g["moved"] for g in mine]
        means = [100 * g["saved"]["mean"] for g in mine]
        halves = [100 * g["saved"]["ci95"] for g in mine]
        ax.errorbar(ks, means, yerr=halves, marker="o", capsize=3, label=learner)
    ax.axhline(0, color="0.5", linewidth=0.8)
    ax.set_xlabel("obstacles moved (k)")
    ax.set_ylabel("actions saved by pretraining [%]")
    ax.set_title(f"{study.maze}: pretrained on the {study.pretrain}, run on the twin", fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def markdown(study: TransferStudy, groups: dict[str, Any], pieces: Sequence[Record]) -> str:
    """The report: one row per learner and k, what pretraining buys, and the pieces that
    stopped or failed."""
    lines = [
        f"# Transfer study: {study.maze}",
        "",
        f"Pretrained for {count_text(study.pretrain_trials, 'trial')} on the {study.pretrain}, "
        f"then {count_text(study.trials, 'trial')} on the twin on a copy with k obstacles moved, "
        "warm (from the pretrained learner) against cold (from scratch), "
        f"{count_text(study.seeds, 'seed')}; mean ± 95% CI; "
        f"twin camera `{study.camera_profile}`. "
        "Settled: the first trial from which every trial took at most 1.5× the shortest path.",
        "",
        "| learner | k | actions warm | actions cold | saved | settled warm | settled cold "
        "| corrections w/c | refused moves w/c |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for g in groups.values():
        w, c = g["warm"], g["cold"]
        lines.append(
            f"| {g['learner']} | {g['moved']} | {_ci(w['total_actions'])} | "
            f"{_ci(c['total_actions'])} | {_ci(g['saved'], 100, '%')} | "
            f"{_ci(w['settled_trial'])} | {_ci(c['settled_trial'])} | "
            f"{_ci(w['corrections'])} / {_ci(c['corrections'])} | "
            f"{_ci(w['refused_moves'])} / {_ci(c['refused_moves'])} |"
        )
    lines += stops_and_failures(pieces, "Stopped (left out of the figures above):", "Failed:")
    return "\n".join(lines) + "\n"


def _ci(stat: dict[str, Any], scale: float = 1.0, unit: str = "") -> str:
    if stat["mean"] is None:
        return "–"
    pattern = "{:.0f}" + unit.replace("{", "{{").replace("}", "}}")
    return mean_ci_text(scale * stat["mean"], scale * stat["ci95"], stat["n"], pattern)
