"""From run records to per-setting statistics with 95% intervals, and the runs' CSV."""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mazelab.stats import band_ci95, mean_ci95, t975
from mazelab.study.stopped import FAILED, OK, STOPPED, count_statuses

Record = dict[str, Any]
METRICS = (
    "total_actions", "corrections", "interventions", "bumps", "touches", "timeouts",
    "timeouts_arrived", "settle_trial", "ir_false_positive_rate", "ir_false_negative_rate",
    "run_wall_seconds",
)  # fmt: skip
"""A run's figures, a CSV column each; one a record from an older version lacks is blank."""
CSV_FIELDS = ("key", "status", "setting", "learner", "seed", *METRICS, "final_path_length",
              "error", "stop")  # fmt: skip
SO_FAR = ("total_actions", "corrections", "interventions", "timeouts")
"""What a stopped run's row gives: its step log's counts up to the stop."""


def flat(record: Record) -> dict[str, Any]:
    """One CSV row: the spec's identity and the scalar metrics (a stopped run's counts up to
    its stop; blank when failed)."""
    spec = record["spec"]
    row: dict[str, Any] = {
        "key": record["key"], "status": record["status"], "setting": spec["setting"],
        "learner": spec["learner"], "seed": spec["seed"], "error": record.get("error", ""),
        "stop": record.get("stop", ""),
    }  # fmt: skip
    if record["status"] == STOPPED:
        row.update({name: record["so_far"][name] for name in SO_FAR})
    if record["status"] == OK:
        result = record["result"]
        for name in METRICS:
            if name.startswith("ir_"):
                row[name] = result["ir"][name[3:]]
            elif name == "run_wall_seconds":
                row[name] = round(record["run_wall_seconds"], 3)
            else:
                row[name] = result.get(name)  # (timeouts_arrived: none before 0.22.0)
        row["final_path_length"] = result["final_path_length"]
    return row


def write_csv(records: Sequence[Record], path: Path) -> None:
    """runs.csv, one row per run, in plan order."""
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, fieldnames=CSV_FIELDS)
        writer.writeheader()
        for record in records:
            writer.writerow(flat(record))


def _stat(values: Sequence[float]) -> dict[str, float | int | None]:
    if not values:
        return {"mean": None, "ci95": None, "n": 0}
    mean, half = mean_ci95(values)
    return {"mean": mean, "ci95": half, "n": len(values)}


def group_stats(records: Sequence[Record]) -> dict[str, Any]:
    """Per setting and learner: the runs that stopped and failed (with their reasons), and
    over the finished ones every metric's mean ± 95% CI, the learning curve and the detection
    curve per surface (mean ± 95% CI over seeds)."""
    groups: dict[tuple[str, str], list[Record]] = {}
    for record in records:
        spec = record["spec"]
        groups.setdefault((spec["setting"], spec["learner"]), []).append(record)
    out: dict[str, Any] = {}
    for (setting, learner), members in groups.items():
        ok = [r for r in members if r["status"] == OK]
        rows = [flat(r) for r in ok]
        entry: dict[str, Any] = {
            "setting": setting,
            "learner": learner,
            "runs": len(members),
            **count_statuses(members),
            "stops": [r["stop"] for r in members if r["status"] == STOPPED],
            "errors": [r["error"] for r in members if r["status"] == FAILED],
            "settled": sum(r["result"]["settle_trial"] is not None for r in ok),
        }
        for name in METRICS:
            entry[name] = _stat([float(row[name]) for row in rows if row[name] is not None])
        if ok:
            curves = np.array([r["result"]["actions_per_trial"] for r in ok], dtype=np.float64)
            mean, half = band_ci95(curves)
            entry["actions_per_trial"] = {"mean": mean.tolist(), "ci95": half.tolist()}
            entry["detection"] = _detection(ok)
        out[f"{setting}/{learner}"] = entry
    return out


def _detection(ok: Sequence[Record]) -> dict[str, Any]:
    detection: dict[str, Any] = {}
    first = ok[0]["result"]["detection"]
    for surface in ("smooth", "rough"):
        if surface not in first:
            continue
        rates = np.array([r["result"]["detection"][surface] for r in ok], dtype=np.float64)
        mean, half = band_ci95(rates)
        fn = [r["result"]["detection"][f"{surface}_false_negative"][0] for r in ok]
        fp = [r["result"]["detection"][f"{surface}_false_positive"][0] for r in ok]
        detection[surface] = {
            "distances_in": first[f"{surface}_distances_in"],
            "mean": mean.tolist(),
            "ci95": half.tolist(),
            "false_negative": _stat(fn),
            "false_positive": _stat(fp),
        }
    return detection


def difference_ci95(a: Sequence[float], b: Sequence[float]) -> tuple[float, float] | None:
    """Mean of b minus mean of a with a Welch 95% half-width; None with fewer than 2 each."""
    if len(a) < 2 or len(b) < 2:
        return None
    va, vb = np.var(a, ddof=1) / len(a), np.var(b, ddof=1) / len(b)
    diff = float(np.mean(b) - np.mean(a))
    se = math.sqrt(va + vb)
    if se == 0:
        return diff, 0.0
    df = (va + vb) ** 2 / (va**2 / (len(a) - 1) + vb**2 / (len(b) - 1))
    return diff, t975(max(1, int(df))) * se
