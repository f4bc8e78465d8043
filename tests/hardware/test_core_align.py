"""ALIGN in the firmware core, under scripted front-IR streams (scenarios 18-21 of
`core_scenarios.c`; the 16-bit AVR run of `test_core_scenarios` covers them too).

The oracle is the geometry ALIGN is meant to find, worked out here in floating point: with
the front IR's verdict changing every quarter turn of the sweep, the ways of the grid lie
half a quarter past the changes (less the lag of the reading); the robot must end on the way
nearest where it started, one full turn on, having turned the short way back onto it. With
a third of the readings flipped (rough cubes' scatter), the sector fit must still find it.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from mazelab.directions import Direction
from mazelab.link.frames import ErrorCode, MsgType
from mazelab.link.messages import decode_align_reply, decode_status_reply
from mazelab.link.results import AlignOutcome
from tests.conftest import REPO_ROOT
from tests.hardware.test_core_scenarios import (  # noqa: F401 (fixtures)
    QUARTER_TICKS,
    STOP_PULSE,
    Line,
    build_host,
    host_trace,
    replies,
    run_on_avr,
    traces,
    wheel,
)

SWEEP_TICKS, LAG_TICKS, TURN = 291, 4.0, 70
PH_SWEEP, PH_ALIGN_TURN = 9, 10


def expected_turn(first_edge: int) -> float:
    """The turn [periods, counter-clockwise positive] from the sweep's end onto the way
    nearest its start, for edges every quarter turn from `first_edge`."""
    way = first_edge - LAG_TICKS + QUARTER_TICKS / 2
    nearest = (way + QUARTER_TICKS / 2) % QUARTER_TICKS - QUARTER_TICKS / 2
    return nearest + 4 * QUARTER_TICKS - SWEEP_TICKS


def periods_in(lines: list[Line], phase: int) -> tuple[int, Line]:
    """How long the trace stays in `phase`, and its first line."""
    start = next(k for k, line in enumerate(lines) if line.phase == phase)
    end = next(k for k in range(start, len(lines)) if lines[k].phase != phase)
    return lines[end].t - lines[start].t, lines[start]


@pytest.mark.parametrize(("scenario", "first_edge"), [(18, 20), (19, 50)])
def test_align_turns_a_full_turn_then_the_short_way_onto_the_nearest_way(
    traces: dict[int, list[Line]],  # noqa: F811
    scenario: int,
    first_edge: int,
) -> None:
    lines = traces[scenario]
    swept, sweep = periods_in(lines, PH_SWEEP)
    assert swept == SWEEP_TICKS, f"the sweep lasted {swept} periods, not a full turn"
    assert wheel(sweep) == (-TURN, TURN), f"the sweep should turn counter-clockwise: {sweep}"
    assert sweep.needs == 1, "the sweep reads the front IR (NEED_IR) every period"
    turned, turn = periods_in(lines, PH_ALIGN_TURN)
    want = expected_turn(first_edge)
    assert abs(turned - abs(want)) <= 1, f"turned back {turned} periods, expected {want:.1f}"
    way = (TURN, -TURN) if want < 0 else (-TURN, TURN)
    assert wheel(turn) == way, f"the turn onto the way goes the short way: {turn}"
    answered = [f for f in replies(lines) if f.type != MsgType.HELLO]
    kinds = [(MsgType(f.type).name, f.seq) for f in answered]
    assert kinds == [("BUSY", 3), ("ALIGN", 2), ("ALIGN", 2), ("STATUS", 4)], kinds
    outcome, reply = decode_align_reply(answered[1].payload)
    assert outcome is AlignOutcome.SQUARED, outcome
    assert reply.command_id == 92 + scenario - 18
    assert reply.heading is Direction.N, "back on the way it started nearest: heading kept"
    assert answered[2].payload == answered[1].payload, "a retried ALIGN gets the cached reply"
    assert decode_status_reply(answered[3].payload).moves == 0, "an ALIGN is no move"
    assert lines[-1].left == lines[-1].right == STOP_PULSE, "motors off at the end"


def test_align_with_nothing_in_reach_sweeps_and_reports_no_edge(
    traces: dict[int, list[Line]],  # noqa: F811
) -> None:
    lines = traces[20]
    swept, _ = periods_in(lines, PH_SWEEP)
    assert swept == SWEEP_TICKS
    assert not any(line.phase == PH_ALIGN_TURN for line in lines), "no edge, no turn"
    answered = [f for f in replies(lines) if f.type != MsgType.HELLO]
    assert [MsgType(f.type).name for f in answered] == ["ALIGN", "ERROR"]
    outcome, reply = decode_align_reply(answered[0].payload)
    assert outcome is AlignOutcome.NO_EDGE, outcome
    assert reply.heading is Direction.N, "no turn onto a way: the heading kept"
    assert answered[1].payload[0] == ErrorCode.BAD_PAYLOAD, "ALIGN takes one byte"


def test_align_finds_the_ways_through_readings_a_third_of_them_flipped(
    traces: dict[int, list[Line]],  # noqa: F811
) -> None:
    """Scenario 21: scenario 18's sweep (its first edge 20 periods in) with a third of the
    front IR's readings the other verdict. The debounced edges spread all over the quarter
    turn; the sector fit over the kept readings places the way within its candidates' step
    (2 periods) and the 4-bit levels' rounding. 0.28.0's core, from the edges alone, turned
    34 periods the other way instead of 21 clockwise."""
    lines = traces[21]
    swept, _ = periods_in(lines, PH_SWEEP)
    assert swept == SWEEP_TICKS
    turned, turn = periods_in(lines, PH_ALIGN_TURN)
    want = expected_turn(20)
    assert abs(turned - abs(want)) <= 2, f"turned back {turned} periods, expected {want:.1f}"
    way = (TURN, -TURN) if want < 0 else (-TURN, TURN)
    assert wheel(turn) == way, f"the turn onto the way goes the short way: {turn}"
    answered = [f for f in replies(lines) if f.type != MsgType.HELLO]
    outcome, reply = decode_align_reply(answered[0].payload)
    assert outcome is AlignOutcome.SQUARED, outcome
    assert reply.heading is Direction.N, "back on the way it started nearest: heading kept"


FIT_CHECK = REPO_ROOT / "tests" / "hardware" / "fit_check.c"
FIT_SWEEPS, FIT_CANDIDATES = 60, 37


def fit_counts(printed: list[str]) -> dict[str, int]:
    assert printed[-1:] == ["end"], f"fit_check did not finish: {printed[-3:]}"
    words = printed[-2].split()
    return {words[k]: int(words[k + 1]) for k in range(0, len(words), 2)}


def test_the_sector_fit_scores_every_candidate_as_a_full_count_does(tmp_path: Path) -> None:
    counts = fit_counts(build_host(tmp_path, FIT_CHECK).splitlines())
    want = {"sweeps": FIT_SWEEPS, "candidates": FIT_SWEEPS * FIT_CANDIDATES}
    assert counts | want == counts, f"fit_check ran {counts}, expected {want}"
    assert counts["mismatches"] == 0, f"scores unlike a full count of the readings: {counts}"
    assert counts["best_differs"] == 0, f"the fit chose another way than a full count: {counts}"


def test_the_sector_fit_is_the_same_under_16_bit_int(tmp_path: Path) -> None:
    host = build_host(tmp_path, FIT_CHECK).splitlines()
    assert run_on_avr(FIT_CHECK, tmp_path) == host, "the 16-bit AVR's fit differs from the host's"


def test_an_align_saved_while_the_fit_runs_restores_the_same(
    traces: dict[int, list[Line]],  # noqa: F811
    host_trace: str,  # noqa: F811
) -> None:
    restored = [(ln.t, ln.phase, ln.left, ln.right, ln.needs, ln.tx) for ln in traces[22]]
    straight = [(ln.t, ln.phase, ln.left, ln.right, ln.needs, ln.tx) for ln in traces[21]]
    assert restored == straight, "the ALIGN restored mid-fit went another way than without"
    saved_at = next(ln for ln in host_trace.splitlines() if ln.startswith("22 restored "))
    fitted = int(saved_at.split()[2])
    assert 0 < fitted < FIT_CANDIDATES, f"saved with {fitted} candidates scored: not mid-fit"
