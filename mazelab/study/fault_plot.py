"""The fault study's picture: per fault, the share of runs that finished and that ended on a
shortest path (Wilson 95% intervals), and a run's corrections, ALIGNs and hands (mean, 95%
CI)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def _shares(groups: dict[str, Any], key: str) -> tuple[np.ndarray, np.ndarray]:
    """Each group's share for `key` and its asymmetric error bars (below, above)."""
    shares, bars = [], []
    for g in groups.values():
        s = g[key]
        share = s["count"] / s["n"] if s["n"] else np.nan
        low, high = s["ci95"] or (np.nan, np.nan)
        shares.append(share)
        bars.append((share - low, high - share))
    return np.asarray(shares), np.asarray(bars).T


def _means(groups: dict[str, Any], key: str) -> tuple[np.ndarray, np.ndarray]:
    """Each group's mean for `key` and its 95% half-width (0 where there is none)."""
    means = [g[key]["mean"] if g[key]["mean"] is not None else np.nan for g in groups.values()]
    halves = [g[key]["ci95"] or 0.0 for g in groups.values()]
    return np.asarray(means, dtype=np.float64), np.asarray(halves, dtype=np.float64)


def plot_faults(by_fault: dict[str, Any], path: Path, title: str) -> Path:
    """Two panels over the faults of `by_fault` (the study summary's): runs finished and on
    a shortest path [share]; corrections, ALIGNs and hands a run."""
    names = list(by_fault)
    x = np.arange(len(names))
    width = 0.38
    fig, (left, right) = plt.subplots(1, 2, figsize=(10.0, 3.9))
    runs = (("finished", "finished"), ("on_shortest", "on a shortest path"))
    for offset, (key, label) in zip((-width / 2, width / 2), runs, strict=True):
        share, bars = _shares(by_fault, key)
        left.bar(x + offset, share, width, yerr=bars, capsize=3, label=label)
    left.set_ylabel("share of the runs (Wilson 95%)")
    left.set_ylim(0, 1.3)  # room for the legend above the bars
    left.set_title("runs", fontsize=10)
    counts = (("corrections", "corrections"), ("aligns", "squared itself (ALIGN)"),
              ("interventions", "hands (the lab assistant)"))  # fmt: skip
    for offset, (key, label) in zip((-width / 1.5, 0.0, width / 1.5), counts, strict=True):
        mean, half = _means(by_fault, key)
        below = np.minimum(half, np.nan_to_num(mean))  # a count's interval stops at 0
        right.bar(x + offset, mean, width / 1.5, yerr=(below, half), capsize=3, label=label)
    right.set_ylabel("a run (mean, 95% CI)")
    right.set_title("corrections, ALIGNs and hands", fontsize=10)
    right.set_ylim(0, max(right.get_ylim()[1], 1.0) * 1.25)
    for ax in (left, right):
        ax.set_xticks(x, names, rotation=25, ha="right", fontsize=8)
        ax.grid(True, axis="y", alpha=0.3)
        ax.legend(fontsize=8, loc="upper left", ncol=2)
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
