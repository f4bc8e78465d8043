"""The paper's experiments in one go: Fig. 5 on the grid (all learners, dyna-18x12) and
Figs. 7–12 on the twin (Q and Q(λ) on the three lab mazes), each over many seeds, with the
paper's figures beside ours where it gives numbers."""

from __future__ import annotations

import json
import logging
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from mazelab.errors import ConfigError
from mazelab.maze.graph import shortest_path_length
from mazelab.maze.io import load_maze
from mazelab.plots import readable_log_y
from mazelab.runs.folder import write_json_atomic
from mazelab.simulation.presets import PAPER_SETTING, paper_comparable
from mazelab.simulation.report import format_table, write_outputs
from mazelab.simulation.simulate import SimulationConfig, run_simulation, summarize
from mazelab.stats import band_ci95, count_text, mean_ci95, mean_ci_text
from mazelab.study.executors import Executor
from mazelab.study.plan import RunSpec
from mazelab.study.run_study import claim_folder
from mazelab.study.worker import RESULT

log = logging.getLogger(__name__)
LAB_MAZES = ("lab-15x15", "lab-6x6-6", "lab-6x6-12")
LAB_LEARNERS = ("q", "q-lambda")
FIGURES: dict[str, tuple[str, list[tuple[str, str]], str]] = {
    "fig7": ("Q-learning, 15x15, 28 obstacles", [("lab-15x15", "q")],
             "oscillates for the first 8 trials, then converges on the shortest path"),
    "fig8": ("Q-learning, 15x15 and 6x6 with 12 obstacles",
             [("lab-15x15", "q"), ("lab-6x6-12", "q")],
             "6x6: little oscillation after about 12 trials, at the minimum"),
    "fig9": ("Q-learning, 6x6 with 6 and with 12 obstacles",
             [("lab-6x6-6", "q"), ("lab-6x6-12", "q")], "12 obstacles converge sooner"),
    "fig10": ("Q and Q(λ), 6x6 with 6 obstacles", [("lab-6x6-6", "q"), ("lab-6x6-6", "q-lambda")],
              "converge at about the same trial; Q(λ) takes fewer actions overall"),
    "fig11": ("Q(λ) and Q, 15x15", [("lab-15x15", "q-lambda"), ("lab-15x15", "q")],
              "Q(λ) below Q after 4 trials; a marked drop after 10"),
    "fig12": ("Q(λ), 6x6 with 6 and with 12 obstacles",
              [("lab-6x6-6", "q-lambda"), ("lab-6x6-12", "q-lambda")],
              "12 obstacles converge sooner"),
}  # fmt: skip


@dataclass(frozen=True)
class ReproduceSpec:
    """How much of the paper to redo."""

    grid_seeds: int = 30
    grid_trials: int = 1000
    twin_seeds: int = 3
    twin_trials: int = 25
    mazes: tuple[str, ...] = LAB_MAZES
    grid_jobs: int = 1

    def __post_init__(self) -> None:
        if not self.mazes:
            raise ConfigError("--mazes", "none given", allowed="one or more maze names or files")
        for maze in self.mazes:  # an unknown one fails here, not after the grid's hours
            load_maze(maze)


def reproduce(
    spec: ReproduceSpec, out: Path, executor: Executor, progress: Callable[[str], None]
) -> dict[str, Any]:
    """Run both parts into `out/grid` and `out/twin`; write the figures and report.md. A
    folder of an earlier reproduce with other options is refused (its twin runs would be
    taken for this one's); with the same options the twin runs already done are kept."""
    claim_folder(out, {"reproduce": {k: v for k, v in asdict(spec).items() if k != "grid_jobs"}})
    progress("grid: Fig. 5")
    grid_config = SimulationConfig(
        maze=PAPER_SETTING[0], seeds=spec.grid_seeds, trials=spec.grid_trials, preset="paper"
    )
    grid_results = run_simulation(grid_config, jobs=spec.grid_jobs)
    grid_summary = summarize(grid_config, grid_results)
    write_outputs(out / "grid", grid_config, grid_results, grid_summary)
    records = _twin_runs(spec, out / "twin", executor, progress)
    twin = _twin_summary(spec, records)
    figures = [_figure(name, twin, out) for name in FIGURES if _covered(name, spec)]
    report = _report(spec, format_table(grid_summary), twin, figures)
    (out / "report.md").write_text(report, encoding="utf-8")
    summary = {"grid": grid_summary, "twin": twin, "figures": [str(f) for f in figures]}
    write_json_atomic(out / "summary.json", summary)
    return summary


def _covered(name: str, spec: ReproduceSpec) -> bool:
    return all(maze in spec.mazes for maze, _ in FIGURES[name][1])


def _twin_runs(
    spec: ReproduceSpec, folder: Path, executor: Executor, progress: Callable[[str], None]
) -> list[dict[str, Any]]:
    specs = [
        RunSpec(str(folder), maze, maze, "smooth", 1.0, learner, seed, spec.twin_trials,
                probe_readings=0)
        for maze in spec.mazes
        for learner in LAB_LEARNERS
        for seed in range(spec.twin_seeds)
    ]  # fmt: skip
    done = {s.key: _read(s.folder / RESULT) for s in specs if (s.folder / RESULT).exists()}
    todo = [s for s in specs if s.key not in done]
    for record in executor.run(todo):
        done[record["key"]] = record
        progress(f"twin: {len(done)}/{len(specs)} runs ({record['key']} {record['status']})")
    return [done[s.key] for s in specs]


def _read(path: Path) -> dict[str, Any]:
    data: dict[str, Any] = json.loads(path.read_text(encoding="utf-8"))
    return data


def _twin_summary(spec: ReproduceSpec, records: list[dict[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for maze in spec.mazes:
        shortest = shortest_path_length(load_maze(maze))
        for learner in LAB_LEARNERS:
            group = [
                r for r in records if r["spec"]["maze"] == maze and r["spec"]["learner"] == learner
            ]
            ok = [r["result"] for r in group if r["status"] == "ok"]
            entry: dict[str, Any] = {"runs": len(group), "failed": len(group) - len(ok),
                                     "shortest_path": shortest}  # fmt: skip
            if ok:
                curves = np.array([r["actions_per_trial"] for r in ok], dtype=np.float64)
                mean, half = band_ci95(curves)
                entry["actions_per_trial"] = {"mean": mean.tolist(), "ci95": half.tolist()}
                entry["total_actions"] = mean_ci95([r["total_actions"] for r in ok])
                entry["on_shortest_path"] = sum(r["final_path_length"] == shortest for r in ok)
                settles = [r["settle_trial"] for r in ok if r["settle_trial"] is not None]
                entry["settle_trial_median"] = float(np.median(settles)) if settles else None
                entry["corrections"] = mean_ci95([r["corrections"] for r in ok])
            out[f"{maze}/{learner}"] = entry
    return out


def _figure(name: str, twin: dict[str, Any], out: Path) -> Path:
    title, lines, _ = FIGURES[name]
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    for maze, learner in lines:
        entry = twin[f"{maze}/{learner}"]
        if "actions_per_trial" not in entry:
            continue
        mean = np.asarray(entry["actions_per_trial"]["mean"])
        half = np.asarray(entry["actions_per_trial"]["ci95"])
        x = np.arange(1, len(mean) + 1)
        ax.fill_between(x, np.maximum(mean - half, 1), mean + half, alpha=0.2)
        ax.plot(x, mean, marker="o", markersize=3, label=f"{maze}, {learner} (n={entry['runs']})")
        ax.axhline(entry["shortest_path"], color="grey", linestyle=":", linewidth=1)
    readable_log_y(ax)
    ax.set_xlabel("trial")
    ax.set_ylabel("actions")
    ax.set_title(f"{name}: {title} (twin, mean and 95% band)", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    path = out / f"{name}.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _report(spec: ReproduceSpec, grid_table: str, twin: dict[str, Any], figures: list[Path]) -> str:
    lines = [
        "# The paper's experiments, reproduced",
        "",
        "## Fig. 5: dyna-18x12 on the grid, paper parameters, "
        f"{count_text(spec.grid_seeds, 'seed')} × "
        f"{count_text(spec.grid_trials, 'trial')} (grid/curves.png)",
        "",
        "```",
        grid_table,
        "```",
        "",
        *(
            []
            if paper_comparable(PAPER_SETTING[0], spec.grid_trials)
            else [
                f"The paper's single runs ({PAPER_SETTING[1]} trials) are set beside ours only "
                f"at --grid-trials {PAPER_SETTING[1]}.",
                "",
            ]
        ),
        "## Figs. 7–12: the lab mazes on the twin, "
        f"{count_text(spec.twin_seeds, 'seed')} × {count_text(spec.twin_trials, 'trial')}, "
        "preset `lab`",
        "",
        "| maze / learner | runs (failed) | total actions | greedy path = shortest | "
        "median settle trial | corrections |",
        "|---|---|---|---|---|---|",
    ]
    for name, e in twin.items():
        if "total_actions" not in e:
            lines.append(f"| {name} | {e['runs']} ({e['failed']}) | – | – | – | – |")
            continue
        total, corr = e["total_actions"], e["corrections"]
        settle = "never" if e["settle_trial_median"] is None else f"{e['settle_trial_median']:g}"
        ok = e["runs"] - e["failed"]
        actions = mean_ci_text(total[0], total[1], ok, "{:,.0f}")
        lines.append(
            f"| {name} | {e['runs']} ({e['failed']}) | {actions} | "
            f"{e['on_shortest_path']}/{ok} (shortest {e['shortest_path']}) | "
            f"{settle} | {mean_ci_text(corr[0], corr[1], ok)} |"
        )
    lines += ["", "What the paper says of each figure (it gives no numbers for them):", ""]
    for path in figures:
        name = path.stem
        lines.append(f"- {name} ({path.name}): {FIGURES[name][0]} — paper: {FIGURES[name][2]}")
    return "\n".join(lines) + "\n"
