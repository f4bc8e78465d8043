"""Plots written as PNG files (matplotlib, off-screen)."""

from __future__ import annotations

import textwrap
from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.ticker import FuncFormatter, LogLocator, MaxNLocator, NullFormatter

from mazelab.stats import band_ci95


def log_ticks(low: float, high: float) -> tuple[float, ...]:
    """The mantissas a log axis from `low` to `high` (> 0) labels: 1, 2, 3, 5 within a
    decade or so, 1, 2, 5 over two, decades alone beyond (enough labels to read a value off,
    never a crowd)."""
    decades = np.log10(high / low)
    if decades <= 1.2:
        return (1.0, 2.0, 3.0, 5.0)
    if decades <= 2.5:
        return (1.0, 2.0, 5.0)
    return (1.0,)


def readable_log_y(ax: Axes) -> None:
    """A log y axis labelled in plain numbers (50, 100, 200; never 3×10¹) at `log_ticks`'s
    values for the axis's range. Call it once the data are drawn."""
    ax.set_yscale("log")
    low, high = ax.get_ylim()
    ax.yaxis.set_major_locator(LogLocator(base=10, subs=log_ticks(low, high)))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
    ax.yaxis.set_minor_formatter(NullFormatter())


def plot_learning_curves(
    curves: Mapping[str, np.ndarray],
    path: Path,
    title: str,
    *,
    ylabel: str = "steps per trial",
    log_y: bool = True,
) -> Path:
    """One panel per learner: mean steps per trial with a 95% band (like the paper's Fig. 5).

    `curves[name]` is a (runs, trials) array; with none (no run finished) the figure says so.
    """
    names = list(curves)
    if not names:
        return _nothing_to_plot(path, title, "no run finished: no learning curve to draw")
    cols = min(4, len(names))
    rows = (len(names) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 2.8 * rows), squeeze=False)
    for ax, name in zip(axes.ravel(), names, strict=False):
        data = np.asarray(curves[name], dtype=np.float64)
        mean, half = band_ci95(data)
        x = np.arange(1, data.shape[1] + 1)
        low = np.maximum(mean - half, data.min(axis=0))  # a log axis cannot show <= 0
        ax.fill_between(x, low, mean + half, alpha=0.3, linewidth=0)
        ax.plot(x, mean, linewidth=1.2)
        ax.set_title(f"{name} (n={data.shape[0]})", fontsize=9)
        ax.set_xlabel("trial", fontsize=8)
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))  # no trial 1.25
        if len(x) > 1:
            ax.set_xlim(x[0], x[-1])  # no trial 0
        ax.set_ylabel(ylabel, fontsize=8)
        if log_y:
            readable_log_y(ax)
        ax.grid(True, alpha=0.3)
        ax.tick_params(labelsize=7)
    for ax in axes.ravel()[len(names) :]:
        ax.set_visible(False)
    # wrap the title to the figure's width: one learner's figure is a single narrow panel
    fig.suptitle(textwrap.fill(title, width=int(11 * 3.6 * cols)), fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _nothing_to_plot(path: Path, title: str, why: str) -> Path:
    """A small figure with the title and why it has nothing to show."""
    fig, ax = plt.subplots(figsize=(4.8, 1.6))
    ax.axis("off")
    ax.text(0.5, 0.5, why, ha="center", va="center", fontsize=9)
    fig.suptitle(textwrap.fill(title, width=52), fontsize=10)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
