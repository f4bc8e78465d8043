"""The progress bar: how often it writes to a terminal and to a file, and what it ends on."""

from __future__ import annotations

import io

import pytest

from mazelab.progress import TTY_REDRAW_EVERY_S, Progress


class Terminal(io.StringIO):
    """A stream that says it is a terminal and counts its writes."""

    def __init__(self) -> None:
        super().__init__()
        self.writes = 0

    def isatty(self) -> bool:
        return True

    def write(self, text: str) -> int:
        self.writes += 1
        return super().write(text)


@pytest.fixture
def clock(monkeypatch: pytest.MonkeyPatch) -> list[float]:
    """The progress module's clock, set by hand [s]."""
    now = [100.0]
    monkeypatch.setattr("mazelab.progress.time.perf_counter", lambda: now[0])
    return now


def test_a_terminal_gets_one_redraw_a_tenth_of_a_second_at_one_count(
    clock: list[float],
) -> None:
    term = Terminal()
    bar = Progress(10, "run", stream=term)
    for step in range(500):  # 500 steps in 0.05 s, the count unmoved
        clock[0] += 0.0001
        bar.draw(f"step {step}")
    assert term.writes == 1, f"{term.writes} redraws in 0.05 s at one count (expected 1)"
    clock[0] += TTY_REDRAW_EVERY_S
    bar.draw("step 500")
    assert term.writes == 2, "no redraw once a tenth of a second had passed"
    assert "step 500" in term.getvalue().split("\r")[-1], "the redraw shows an old note"


def test_a_terminal_is_redrawn_at_once_when_the_count_moves(clock: list[float]) -> None:
    term = Terminal()
    bar = Progress(10, "run", stream=term)
    bar.draw("trial 1, 0 actions so far")
    bar.done = 1
    bar.draw("trial 1 took 170 actions")
    assert term.writes == 2, "a finished trial waited for the clock"
    assert "1/10" in term.getvalue().split("\r")[-1]
    assert "trial 1 took 170 actions" in term.getvalue().split("\r")[-1]


def test_closing_shows_the_note_held_back(clock: list[float]) -> None:
    term = Terminal()
    bar = Progress(10, "run", stream=term)
    bar.draw("trial 1, 1 actions so far")
    bar.draw("trial 1, 2 actions so far")  # held back: no time has passed
    bar.close()
    last = term.getvalue().rstrip("\n").split("\r")[-1]
    assert "trial 1, 2 actions so far" in last, f"the bar ended on {last.strip()!r}"
    assert term.getvalue().endswith("\n")


def test_closing_without_anything_held_adds_only_the_line_end(clock: list[float]) -> None:
    term = Terminal()
    bar = Progress(10, "run", stream=term)
    bar.draw("trial 1, 1 actions so far")
    bar.close()
    assert term.writes == 2, "close() redrew a bar that was up to date"


def test_a_file_gets_a_line_a_tenth_of_the_work(clock: list[float]) -> None:
    log = io.StringIO()
    bar = Progress(100, "study", stream=log)
    for _ in range(100):
        clock[0] += 0.01
        bar.advance("one more")
    bar.close()
    lines = log.getvalue().splitlines()
    assert len(lines) == 11, f"{len(lines)} lines for 100 items (expected 0/100 to 100/100)"
    assert lines[-1].startswith("study [" + "#" * 30 + "] 100/100")
