"""Writing a simulation's results: summary.json, runs.csv, curves.png and a printed table."""

from __future__ import annotations

import csv
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mazelab.plots import plot_learning_curves
from mazelab.simulation.simulate import RunResult, SimulationConfig
from mazelab.stats import count_text

CURVE_TRIALS = 200


def write_outputs(
    out_dir: Path, config: SimulationConfig, results: Sequence[RunResult], summary: dict[str, Any]
) -> list[Path]:
    """Write summary.json, runs.csv and curves.png into `out_dir`; returns the paths."""
    out_dir.mkdir(parents=True, exist_ok=True)
    summary_path = out_dir / "summary.json"
    summary_path.write_text(json.dumps(summary, indent=2, sort_keys=False) + "\n", encoding="utf-8")
    runs_path = out_dir / "runs.csv"
    with runs_path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(
            ["learner", "seed", "total_steps", "final_path", "bumps", "gave_up", "seconds"]
        )
        for r in results:
            writer.writerow(
                [
                    r.learner,
                    r.seed,
                    r.total_steps,
                    "" if r.final_path is None else r.final_path,
                    r.bumps,
                    r.gave_up,
                    f"{r.seconds:.4f}",
                ]
            )
    first = min(CURVE_TRIALS, config.trials)
    curves = {
        name: np.array([r.steps_per_trial[:first] for r in results if r.learner == name])
        for name in config.learners
    }
    curves_path = plot_learning_curves(
        curves,
        out_dir / "curves.png",
        f"{config.maze}: steps per trial, first {first} trials, mean and 95% band "
        f"over {count_text(config.seeds, 'seed')} ({config.preset})",
    )
    return [summary_path, runs_path, curves_path]


def format_table(summary: dict[str, Any]) -> str:
    """The summary as a fixed-width table, with the paper's figure where it has one."""
    with_paper = any("paper" in e for e in summary["learners"].values())
    head = (
        f"{'learner':18s} {'total steps':>19s} {'above floor':>11s} {'path med':>8s} "
        f"{'optimal':>7s} {'s/run':>6s}"
    ) + (f" {'paper':>7s} {'paper pct':>9s}" if with_paper else "")
    overrides = summary.get("overrides") or {}
    given = ", ".join(f"{k.replace('_', '-')} {v:g}" if isinstance(v, float) else f"{k} {v}"
                      for k, v in overrides.items())  # fmt: skip
    lines = [
        f"maze {summary['maze']}: shortest path {summary['shortest_path']}, "
        f"{count_text(summary['seeds'], 'seed')} x {count_text(summary['trials'], 'trial')}, "
        f"preset {summary['preset']}" + (f" with {given}" if given else ""),
        f"exploration floor: {summary['exploration_floor_paper_schedule_steps']:,.0f} steps for "
        "ε-greedy on Q* with the paper's ε schedule (above floor: against each learner's own "
        "schedule)",
        head,
        "-" * len(head),
    ]
    for name, e in summary["learners"].items():
        paper = e.get("paper")
        median = e["final_path_median"]
        paper_steps = f"{paper['total_steps']}" if paper else ""
        paper_pct = f"{paper['total_steps_percentile']:.0f}%" if paper else ""
        half = f"{e['total_steps_ci95']:>6,.0f}" if summary["seeds"] > 1 else f"{'n/a':>6s}"
        lines.append(
            f"{name:18s} {e['total_steps_mean']:>10,.0f} ± {half} "  # one seed: no interval
            f"{e['steps_above_floor_mean']:>11,.0f} "
            f"{'loops' if median is None else f'{median:g}':>8s} "
            f"{e['optimal_path_fraction']:>7.0%} {e['seconds_per_run_mean']:>6.2f}"
            + (f" {paper_steps:>7s} {paper_pct:>9s}" if with_paper else "")
        )
    below = [name for name, e in summary["learners"].items() if e["steps_above_floor_mean"] < 0]
    if below:
        lines.append(
            f"below the floor: {', '.join(below)} (the floor is plain ε-greedy's; environmental "
            "information rules out bumps, back-steps and revisits that it still makes)"
        )
    return "\n".join(lines)
