"""The log axes of the run and study plots are labelled in plain numbers."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import pytest

from mazelab.plots import log_ticks, readable_log_y


def labels_for(values: list[float]) -> list[str]:
    """The y tick labels a drawn log axis shows for `values`, within its limits."""
    fig, ax = plt.subplots()
    ax.plot(range(len(values)), values)
    readable_log_y(ax)
    fig.canvas.draw()
    low, high = ax.get_ylim()
    shown = [t.get_text() for t in ax.get_yticklabels() if low <= t.get_position()[1] <= high]
    plt.close(fig)
    return shown


@pytest.mark.parametrize(
    ("values", "expected"),
    [
        ([34, 266, 54], ["50", "100", "200"]),  # the README's run: one decade
        ([30, 3000], ["50", "100", "200", "500", "1000", "2000"]),  # two decades
        ([12, 40000], ["10", "100", "1000", "10000"]),  # more: decades alone
    ],
    ids=["one decade", "two decades", "four decades"],
)
def test_a_log_axis_shows_plain_numbers_at_readable_steps(
    values: list[float], expected: list[str]
) -> None:
    shown = labels_for(values)
    assert shown == expected, f"y labels {shown} for data {values}, wanted {expected}"


def test_the_mantissas_thin_out_as_the_range_grows() -> None:
    assert log_ticks(34, 266) == (1.0, 2.0, 3.0, 5.0)
    assert log_ticks(30, 3000) == (1.0, 2.0, 5.0)
    assert log_ticks(10, 10**5) == (1.0,)
