"""The statistics helpers against independent oracles: Student's t quantiles by integrating
its density, the interval's coverage on seeded normal samples, percentiles by counting."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mazelab.stats import (
    band_ci95,
    count_text,
    mean_ci95,
    mean_ci_text,
    percentile_of,
    share_text,
    t975,
    wilson_ci95,
)


def _t_cdf(x: float, df: int, steps: int = 20_000) -> float:
    """P(T <= x) for x >= 0: 1/2 plus Simpson's rule on the density from 0 to x."""
    log_c = math.lgamma((df + 1) / 2) - math.lgamma(df / 2) - 0.5 * math.log(df * math.pi)
    xs = np.linspace(0.0, x, steps + 1)
    density = np.exp(log_c - (df + 1) / 2 * np.log1p(xs * xs / df))
    h = x / steps
    area = (
        h / 3 * (density[0] + density[-1] + 4 * density[1:-1:2].sum() + 2 * density[2:-1:2].sum())
    )
    return 0.5 + float(area)


def _t_quantile_975(df: int) -> float:
    low, high = 0.0, 20.0
    for _ in range(50):
        mid = (low + high) / 2
        low, high = (mid, high) if _t_cdf(mid, df) < 0.975 else (low, mid)
    return (low + high) / 2


@pytest.mark.parametrize("df", [1, 2, 3, 5, 10, 20, 30, 35, 50, 100, 1000])
def test_t975_matches_the_integrated_density(df: int) -> None:
    exact = _t_quantile_975(df)
    tolerance = 2e-3 if df <= 30 else 6e-3  # a 3-decimal table, then interpolation in 1/df
    assert abs(t975(df) - exact) < tolerance, f"df {df}: {t975(df)} against {exact:.4f}"


def test_t975_refuses_no_degrees_of_freedom() -> None:
    with pytest.raises(ValueError, match="degrees of freedom 0"):
        t975(0)


@pytest.mark.parametrize("n", [2, 5, 20])
def test_the_interval_covers_the_true_mean_95_percent_of_the_time(n: int) -> None:
    rng = np.random.default_rng(7)
    trials = 4000
    covered = 0
    for _ in range(trials):
        sample = rng.normal(3.0, 2.0, size=n)
        mean, half = mean_ci95(list(sample))
        covered += abs(mean - 3.0) <= half
    rate = covered / trials
    # binomial spread of 4000 draws at p = 0.95: sd 0.0034; 4 sd either side
    assert abs(rate - 0.95) < 0.014, f"n {n}: covered {rate:.3f}"


def test_one_value_has_its_mean_and_no_interval() -> None:
    assert mean_ci95([4.0]) == (4.0, 0.0)
    with pytest.raises(ValueError, match="no values"):
        mean_ci95([])
    mean, half = band_ci95(np.array([[1.0, 2.0]]))
    assert list(mean) == [1.0, 2.0]
    assert list(half) == [0.0, 0.0]


def test_band_is_the_interval_of_each_column() -> None:
    curves = np.array([[1.0, 10.0], [3.0, 14.0], [2.0, 12.0]])
    mean, half = band_ci95(curves)
    for column in range(2):
        m, h = mean_ci95(list(curves[:, column]))
        assert mean[column] == pytest.approx(m)
        assert half[column] == pytest.approx(h)


def test_percentile_counts_ties_as_half() -> None:
    values = [1.0, 2.0, 2.0, 3.0]
    assert percentile_of(2.0, values) == 50.0  # one below, two ties: (1 + 1) / 4
    assert percentile_of(0.0, values) == 0.0
    assert percentile_of(5.0, values) == 100.0


def test_mean_ci_text_marks_a_single_value() -> None:
    assert mean_ci_text(12.345, 1.5, 5) == "12.3 ± 1.5"
    assert mean_ci_text(12.345, 0.0, 1) == "12.3 (n = 1, no interval)"
    assert mean_ci_text(1234.0, 56.0, 3, "{:,.0f}") == "1,234 ± 56"
    assert mean_ci_text(40.0, 2.0, 2, "{:.1f}%") == "40.0% ± 2.0%"


def test_count_text_says_one_seed_and_two_seeds() -> None:
    assert count_text(1, "seed") == "1 seed"
    assert count_text(2, "seed") == "2 seeds"
    assert count_text(0, "run") == "0 runs"


@pytest.mark.parametrize(
    ("successes", "n", "low", "high"),
    [(7, 10, 0.3968, 0.8922), (2, 3, 0.2077, 0.9385), (0, 3, 0.0, 0.5615), (3, 3, 0.4385, 1.0)],
    ids=["7 of 10", "2 of 3", "none of 3", "all of 3"],
)
def test_wilson_interval_matches_the_score_formula(
    successes: int, n: int, low: float, high: float
) -> None:
    got = wilson_ci95(successes, n)
    assert got == pytest.approx((low, high), abs=5e-5), f"{successes} of {n}: {got}"


def test_wilson_interval_covers_the_true_share_about_95_percent_of_the_time() -> None:
    rng = np.random.default_rng(3)
    truth, n = 0.3, 40
    hits = sum(
        low <= truth <= high
        for low, high in (wilson_ci95(int(rng.binomial(n, truth)), n) for _ in range(4000))
    )
    assert 0.93 <= hits / 4000 <= 0.97, f"covered {hits / 4000:.3f} of the time"


def test_share_text_and_bad_counts() -> None:
    assert share_text(2, 3) == "2 of 3 (21–94%)"
    with pytest.raises(ValueError, match="4 of 3"):
        wilson_ci95(4, 3)
