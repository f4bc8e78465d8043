"""Small statistics helpers: mean with a Student-t 95% interval (and its text), a
proportion's Wilson interval, percentiles."""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

# Two-sided 95% Student-t quantiles t(0.975, df) for df = 1..30; beyond, interpolated in 1/df.
_T975 = [
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
    2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
    2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042,
]  # fmt: skip
_T975_TAIL = [(30, 2.042), (40, 2.021), (60, 2.000), (120, 1.980), (math.inf, 1.960)]


def t975(df: int) -> float:
    """The 97.5% quantile of Student's t with `df` degrees of freedom."""
    if df < 1:
        raise ValueError(f"degrees of freedom {df} (allowed: >= 1)")
    if df <= 30:
        return _T975[df - 1]
    for (d0, t0), (d1, t1) in itertools.pairwise(_T975_TAIL):
        if d0 <= df <= d1:
            w = (1 / d0 - 1 / df) / (1 / d0 - (0 if math.isinf(d1) else 1 / d1))
            return t0 + w * (t1 - t0)
    return 1.960


def mean_ci95(values: Sequence[float]) -> tuple[float, float]:
    """(mean, half-width of the 95% confidence interval of the mean); 0 width for n < 2."""
    data = np.asarray(values, dtype=np.float64)
    if data.size == 0:
        raise ValueError("no values")
    mean = float(data.mean())
    if data.size < 2:
        return mean, 0.0
    sem = float(data.std(ddof=1)) / math.sqrt(data.size)
    return mean, t975(int(data.size) - 1) * sem


def mean_ci_text(mean: float, half: float, n: int, pattern: str = "{:.1f}") -> str:
    """ "mean ± half" in `pattern`; from a single value the mean alone, marked as such (one
    value has no interval: its 0 half-width from `mean_ci95` is not a measured one)."""
    if n < 2:
        return f"{pattern.format(mean)} (n = 1, no interval)"
    return f"{pattern.format(mean)} ± {pattern.format(half)}"


Z975 = 1.959963984540054  # the standard normal's 97.5% quantile


def wilson_ci95(successes: int, n: int) -> tuple[float, float]:
    """(low, high) of the Wilson score 95% interval of a proportion seen `successes` times in
    `n` trials: always inside 0..1, and not of zero width at 0 or n (a mean ± t·sem of 0/1
    values is neither: 2 of 3 gives 67% ± 143%)."""
    if n < 1 or not 0 <= successes <= n:
        raise ValueError(f"{successes} of {n} (allowed: 0 <= successes <= n, n >= 1)")
    share, z2 = successes / n, Z975**2
    scale = 1 + z2 / n
    centre = (share + z2 / (2 * n)) / scale
    half = Z975 * math.sqrt(share * (1 - share) / n + z2 / (4 * n * n)) / scale
    return max(0.0, centre - half), min(1.0, centre + half)


def share_text(successes: int, n: int) -> str:
    """'2 of 3 (21–94%)': a count of `n` and its Wilson 95% interval."""
    low, high = wilson_ci95(successes, n)
    return f"{successes} of {n} ({100 * low:.0f}–{100 * high:.0f}%)"


def mean_ci_record(values: Sequence[float], digits: int = 4) -> dict[str, Any]:
    """{"mean", "ci95", "n"} of `values` (the mean and its 95% half-width, rounded to
    `digits`), JSON-ready; None for both with no values."""
    if not values:
        return {"mean": None, "ci95": None, "n": 0}
    mean, half = mean_ci95(values)
    return {"mean": round(mean, digits), "ci95": round(half, digits), "n": len(values)}


def share_record(outcomes: Sequence[bool]) -> dict[str, Any]:
    """{"count", "n", "ci95"}: how many of `outcomes` are true, with the Wilson 95% interval
    of the share (None with no outcomes), JSON-ready."""
    if not outcomes:
        return {"count": 0, "n": 0, "ci95": None}
    low, high = wilson_ci95(sum(outcomes), len(outcomes))
    return {"count": sum(outcomes), "n": len(outcomes), "ci95": [round(low, 4), round(high, 4)]}


def count_text(n: int, noun: str) -> str:
    """'1 seed', '3 seeds': a count and its noun (plural by an s)."""
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def percentile_of(value: float, values: Sequence[float]) -> float:
    """Share of `values` (in percent) that lie below `value`, counting ties as half."""
    data = np.asarray(values, dtype=np.float64)
    below = float(np.sum(data < value))
    ties = float(np.sum(data == value))
    return 100.0 * (below + 0.5 * ties) / data.size


def band_ci95(curves: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Column means and 95% half-widths of a (runs, points) array."""
    mean = curves.mean(axis=0)
    if curves.shape[0] < 2:
        return mean, np.zeros_like(mean)
    sem = curves.std(axis=0, ddof=1) / math.sqrt(curves.shape[0])
    return mean, t975(curves.shape[0] - 1) * sem
