"""`mazelab study faults`: how the loop copes with a lab's faults, one at a time.

Per maze × learner × fault × seed: a twin run with that fault; per fault (and per maze and
fault): the runs that finished and those on a shortest path (counts with Wilson 95%
intervals), the corrections and the lab assistant's hands (totals, and mean ± 95% CI over
the runs), and why the others stopped; into runs.csv, summary.json, faults.png and
report.md. Finished pieces are kept: an interrupted study resumes.
"""

from __future__ import annotations

import csv
import dataclasses
import json
from collections import Counter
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
from mazelab.study.executors import Executor
from mazelab.study.fault_plot import plot_faults
from mazelab.study.faults import RESULT, Fault, FaultSpec
from mazelab.study.run_study import Progress, run_planned
from mazelab.study.stopped import after_text

FAULT_SWEEP = ("none", "drift", "line-miss", "byte-loss", "rough")  # the sweep the docs report


@dataclass(frozen=True)
class FaultStudy:
    """The study's options."""

    mazes: tuple[str, ...] = ("lab-6x6-6", "lab-6x6-12")
    learners: tuple[str, ...] = ("q", "dyna", "fast-q-lambda", "env-q")
    faults: tuple[Fault, ...] = tuple(Fault.named(name) for name in FAULT_SWEEP)
    seeds: int = 2
    first_seed: int = 0
    trials: int = 10
    preset: str = "lab"
    interventions: int = 3

    def __post_init__(self) -> None:
        for learner in self.learners:
            if learner not in learner_names():
                raise ConfigError("--learners", repr(learner), allowed=", ".join(learner_names()))
        if self.interventions < 0:
            raise ConfigError("--interventions", f"{self.interventions}", allowed=">= 0")
        for maze in self.mazes:
            load_maze(maze)  # an unknown maze fails now, in one line
        labels = [fault.label for fault in self.faults]
        if len(set(labels)) < len(labels):
            raise ConfigError("--faults", " ".join(labels), allowed="each fault and size once")

    def as_dict(self) -> dict[str, Any]:
        """Plain data for study.json."""
        return json.loads(json.dumps(dataclasses.asdict(self)))  # type: ignore[no-any-return]

    def _run_settings(self) -> tuple[int, str, int]:
        return self.trials, self.preset, self.interventions

    def plan(self, folder: Path) -> list[FaultSpec]:
        """One piece of work per maze, learner, fault and seed."""
        return [
            FaultSpec(str(folder), maze, learner, fault, seed, *self._run_settings())
            for maze in self.mazes
            for fault in self.faults
            for learner in self.learners
            for seed in range(self.first_seed, self.first_seed + self.seeds)
        ]


def run_faults(
    study: FaultStudy,
    folder: Path,
    executor: Executor,
    progress: Progress | None = None,
    retry_failed: bool = False,
) -> dict[str, Any]:
    """Every piece of `study` into `folder`; the report at the end."""
    head, ordered = run_planned(study, folder, RESULT, executor, progress, retry_failed)
    labels = [fault.label for fault in study.faults]
    by_fault = {label: outcome([r for r in ordered if r["fault"] == label]) for label in labels}
    summary: dict[str, Any] = {
        **head,
        "by_fault": by_fault,
        "by_maze_and_fault": {
            f"{maze} {label}": outcome(
                [r for r in ordered if r["maze"] == maze and r["fault"] == label]
            )
            for maze in study.mazes
            for label in labels
        },
        "all": outcome(ordered),
    }
    write_runs_csv(ordered, folder / "runs.csv")
    write_json_atomic(folder / "summary.json", summary, indent=2)
    plot_faults(by_fault, folder / "faults.png", f"Fault study: {', '.join(study.mazes)}")
    (folder / "report.md").write_text(markdown(study, summary, ordered), encoding="utf-8")
    return summary


def outcome(records: Sequence[Record]) -> dict[str, Any]:
    """What runs of one group came to: finished and on a shortest path (counts, Wilson 95%
    intervals), corrections and hands (totals; mean ± 95% CI per run), ALIGNs (totals), and
    why the rest stopped."""
    done = [r["result"] for r in records if r["status"] == "ok"]
    stops = Counter(str(r["stop"]).partition(":")[0] for r in done if not r["finished"])
    return {
        "runs": len(done),
        "failed": len(records) - len(done),
        "finished": share_record([bool(r["finished"]) for r in done]),
        "on_shortest": share_record([bool(r["on_shortest"]) for r in done]),
        "corrections": mean_ci_record([r["corrections"] for r in done]),
        "interventions": mean_ci_record([r["interventions"] for r in done]),
        "corrections_total": sum(r["corrections"] for r in done),
        "interventions_total": sum(r["interventions"] for r in done),
        "aligns": mean_ci_record([r.get("aligns", 0) for r in done]),
        "aligns_total": sum(r.get("aligns", 0) for r in done),
        "stops": dict(sorted(stops.items())),
    }


CSV_FIELDS = ("finished", "on_shortest", "trials_done", "total_actions", "final_path",
              "corrections", "interventions", "aligns", "timeouts", "link_retries",
              "stop")  # fmt: skip


def write_runs_csv(records: Sequence[Record], path: Path) -> None:
    """One row per piece."""
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(["maze", "learner", "fault", "seed", "status", *CSV_FIELDS,
                         "shortest_path", "seconds"])  # fmt: skip
        for r in records:
            res = r.get("result", {})
            writer.writerow([r["maze"], r["learner"], r["fault"], r["seed"], r["status"],
                             *(res.get(k) for k in CSV_FIELDS), r["shortest_path"],
                             r["seconds"]])  # fmt: skip


def _row(name: str, g: dict[str, Any]) -> str:
    runs = "–" if g["runs"] == 0 else str(g["runs"])
    if g["failed"]:
        runs += f" ({g['failed']} failed)"

    def share(s: dict[str, Any]) -> str:
        return "–" if s["n"] == 0 else share_text(s["count"], s["n"])

    def per_run(s: dict[str, Any], total: int) -> str:
        if s["n"] < 2:
            return "–" if s["mean"] is None else str(total)
        return f"{total} ({mean_ci_text(s['mean'], s['ci95'], s['n'])})"

    stops = ", ".join(f"{kind} {n}" for kind, n in g["stops"].items()) or "–"
    return (
        f"| {name} | {runs} | {share(g['finished'])} | {share(g['on_shortest'])} | "
        f"{per_run(g['corrections'], g['corrections_total'])} | "
        f"{per_run(g['interventions'], g['interventions_total'])} | {g['aligns_total']} | "
        f"{stops} |"
    )


HEADER = [
    "| {what} | runs | finished | on a shortest path | corrections: total (a run) "
    "| hands: total (a run) | squared itself | stopped by |",
    "|---|---|---|---|---|---|---|---|",
]


def markdown(study: FaultStudy, summary: dict[str, Any], records: Sequence[Record]) -> str:
    """The report: a row per fault, then per maze and fault; the stops and failures."""
    lifts = count_text(study.interventions, "time")
    hands = f"the lab assistant may lift the robot {lifts} a run"
    if not study.interventions:
        hands = "no lab assistant (as on the real robot)"
    lines = [
        f"# Fault study: {', '.join(study.mazes)}",
        "",
        f"Twin runs of {study.trials} trials, `{', '.join(study.learners)}` "
        f"(preset {study.preset}), {count_text(study.seeds, 'seed')} from {study.first_seed}; "
        f"{hands}. Finished and on a shortest path: how many, with the share's Wilson 95% "
        "interval; corrections and hands: the total, and a run's mean ± 95% CI (from 2 runs on).",
        "",
        *(h.format(what="fault") for h in HEADER),
        *(_row(label, g) for label, g in summary["by_fault"].items()),
        _row("all", summary["all"]),
    ]
    if len(study.mazes) > 1:
        lines += ["", *(h.format(what="maze, fault") for h in HEADER)]
        lines += [_row(key, g) for key, g in summary["by_maze_and_fault"].items()]
    stopped = [r for r in records if r["status"] == "ok" and not r["result"]["finished"]]
    if stopped:
        lines += ["", "Stopped:", ""]
        for r in stopped:
            res = r["result"]
            lines.append(f"- {r['key']} (after {after_text(res)}): {res['stop']}")
    failures = [r for r in records if r["status"] != "ok"]
    if failures:
        lines += ["", "Failed:", ""]
        lines += [f"- {r['key']}: {r['error']}" for r in failures]
    return "\n".join(lines) + "\n"
