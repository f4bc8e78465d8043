"""A study's plots and its short markdown report: what differs between surfaces, and how
sure we are (95% intervals; Welch intervals for differences)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from mazelab.plots import plot_learning_curves
from mazelab.stats import count_text, mean_ci_text
from mazelab.study.aggregate import Record, difference_ci95, flat
from mazelab.study.stopped import OK, stops_and_failures

COMPARED = (
    ("total_actions", "total actions", "{:,.0f}"),
    ("corrections", "vision corrections", "{:.1f}"),
    ("bumps", "refused moves (IR or touch)", "{:.1f}"),
    ("touches", "touch activations", "{:.1f}"),
    ("settle_trial", "trial where the path settles", "{:.1f}"),
    ("ir_false_negative_rate", "IR false-negative rate in the run", "{:.3f}"),
    ("ir_false_positive_rate", "IR false-positive rate in the run", "{:.3f}"),
    ("run_wall_seconds", "wall seconds a run", "{:.1f}"),
)


def plot_detection(groups: dict[str, Any], path: Path) -> Path:
    """Detection probability against distance, one line (with its 95% band) per surface
    (with none, the figure says no run finished)."""
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    drawn: set[str] = set()
    for entry in groups.values():
        for surface, curve in entry.get("detection", {}).items():
            label = surface if surface == "smooth" else f"{surface} ({entry['setting']})"
            if label in drawn:
                continue
            drawn.add(label)
            x = np.asarray(curve["distances_in"])
            mean, half = np.asarray(curve["mean"]), np.asarray(curve["ci95"])
            ax.fill_between(x, np.clip(mean - half, 0, 1), np.clip(mean + half, 0, 1), alpha=0.2)
            ax.plot(x, mean, marker="o", markersize=3, label=label)
    if not drawn:  # every run stopped or failed before its probe
        ax.text(0.35, 0.5, "no run finished: no detection curve to draw", ha="center",
                va="center", transform=ax.transAxes, fontsize=9)  # fmt: skip
        ax.set_xlim(0.5, 4.0)
    ax.axvline(3.0, color="grey", linestyle="--", linewidth=1, label="rated range (3 in)")
    ax.set_xlabel("distance from the front IR to the cube face [in]")
    ax.set_ylabel("detection probability")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("front IR detection against distance (mean over seeds, 95% band)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_learning(records: Sequence[Record], path: Path, title: str) -> Path:
    """Actions per trial, a panel per setting and learner, mean with a 95% band."""
    curves: dict[str, list[list[int]]] = {}
    for record in records:
        if record["status"] == OK:
            spec = record["spec"]
            name = f"{spec['setting']} / {spec['learner']}"
            curves.setdefault(name, []).append(record["result"]["actions_per_trial"])
    arrays = {name: np.asarray(c, dtype=np.float64) for name, c in curves.items()}
    return plot_learning_curves(arrays, path, title, ylabel="actions per trial")


def _fmt(stat: dict[str, Any], pattern: str) -> str:
    if stat["mean"] is None:
        return "–"
    return mean_ci_text(stat["mean"], stat["ci95"], stat.get("n", 2), pattern)


def markdown(study: dict[str, Any], groups: dict[str, Any], records: Sequence[Record]) -> str:
    """The report: set-up, a table per setting, detection at each distance, the differences."""
    lines = [
        f"# Surfaces study on {study['maze']}",
        "",
        f"{count_text(study['seeds'], 'seed')} × learners {', '.join(study['learners'])} × "
        "settings "
        f"{', '.join(sorted({e['setting'] for e in groups.values()}))}; "
        f"{count_text(study['trials'], 'trial')} a run, preset `{study['preset']}`, camera "
        f"`{study.get('camera_profile', 'ideal')}`, executor: {study['executor']}. "
        "Figures are over the runs that finished, with 95% intervals (Student t over seeds); "
        "a run that stopped (the loop could not bring the robot back, its hands spent) is "
        "counted apart.",
        "",
        "| setting / learner | runs finished (stopped, failed) | "
        + " | ".join(c[1] for c in COMPARED)
        + " |",
        "|---|---|" + "---|" * len(COMPARED),
    ]
    for name, entry in groups.items():
        cells = [_fmt(entry[m], f) for m, _, f in COMPARED]
        stopped, failed = entry["stopped"], entry["failed"]
        finished = entry["runs"] - stopped - failed
        lines.append(f"| {name} | {finished} ({stopped}, {failed}) | " + " | ".join(cells) + " |")
    lines += ["", "Front-IR detection probability (probe runs, 95% interval over seeds):", ""]
    lines += _detection_table(groups)
    lines += ["", "## What differs from smooth cubes", ""]
    lines += _differences(records)
    lines += stops_and_failures(records, "## Stopped runs", "## Failed runs", quote="`")
    return "\n".join(lines) + "\n"


def _detection_table(groups: dict[str, Any]) -> list[str]:
    seen: dict[str, dict[str, Any]] = {}
    for entry in groups.values():
        for surface, curve in entry.get("detection", {}).items():
            label = surface if surface == "smooth" else f"{surface} ({entry['setting']})"
            seen.setdefault(label, curve)
    if not seen:
        return ["(no run finished)"]
    distances = next(iter(seen.values()))["distances_in"]
    rows = [
        "| surface | " + " | ".join(f"{d:g} in" for d in distances) + " | FN next cell | FP |",
        "|---|" + "---|" * (len(distances) + 2),
    ]
    for label, curve in seen.items():
        cells = [f"{m:.2f} ± {h:.2f}" for m, h in zip(curve["mean"], curve["ci95"], strict=True)]
        fn, fp = curve["false_negative"], curve["false_positive"]
        rows.append(
            f"| {label} | " + " | ".join(cells) + f" | {_fmt(fn, '{:.3f}')} | "
            f"{_fmt(fp, '{:.3f}')} |"
        )
    return rows


def _differences(records: Sequence[Record]) -> list[str]:
    by: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for record in records:
        if record["status"] == OK:
            row = flat(record)
            by.setdefault((row["setting"], row["learner"]), []).append(row)
    out = []
    for (setting, learner), rows in sorted(by.items()):
        base = by.get(("smooth", learner))
        if setting == "smooth" or base is None:
            continue
        for metric, label, pattern in COMPARED:
            a = [float(r[metric]) for r in base if r[metric] is not None]
            b = [float(r[metric]) for r in rows if r[metric] is not None]
            diff = difference_ci95(a, b)
            if diff is None:
                continue
            d, half = diff
            verdict = _verdict(d, half)
            out.append(
                f"- {setting} vs smooth, {learner}, {label}: {pattern.format(d)} "
                f"(± {pattern.format(half)}) — {verdict}"
            )
    out += _detection_differences(records)
    return out or ["(needs at least two finished runs per setting)"]


def _verdict(diff: float, half: float) -> str:
    if diff == 0 and half == 0:
        return "identical in every run"
    return "clear" if abs(diff) > half else "not distinguishable with these seeds"


def _detection_differences(records: Sequence[Record], at_in: float = 2.5) -> list[str]:
    """Per-seed detection rate at `at_in` inches, each setting's rough cubes against smooth."""
    rates: dict[str, list[float]] = {}
    for record in records:
        if record["status"] != OK:
            continue
        detection = record["result"]["detection"]
        for surface in ("smooth", "rough"):
            if surface in detection:
                k = detection[f"{surface}_distances_in"].index(at_in)
                label = "smooth" if surface == "smooth" else record["spec"]["setting"]
                rates.setdefault(label, []).append(detection[surface][k])
    out = []
    for label, values in sorted(rates.items()):
        if label == "smooth" or "smooth" not in rates:
            continue
        diff = difference_ci95(rates["smooth"], values)
        if diff is not None:
            d, half = diff
            verdict = _verdict(d, half)
            out.append(
                f"- {label} (rough cubes) vs smooth, IR detection at {at_in:g} in: "
                f"{np.mean(values):.2f} against {np.mean(rates['smooth']):.2f}, difference "
                f"{d:+.2f} (± {half:.2f}) — {verdict}"
            )
    return out
