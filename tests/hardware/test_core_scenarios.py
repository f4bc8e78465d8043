"""The firmware core under scripted sensor streams, on the host and on a 16-bit-int AVR.

`core_scenarios.c` runs each scenario through the C core and prints a trace; these tests
build it with the host compiler and check what each scenario must show, decoding the reply
bytes with mazelab's own codec. The same program built with avr-gcc (int is 16 bits there)
and run in simavr must print the same trace line for line: that is what catches arithmetic
that overflows on the Handy Board (`left * 800 / 100` gave a pulse of 2544, not 3200).
CI installs gcc-avr, avr-libc and simavr and sets MAZELAB_REQUIRE_AVR=1, so there the AVR
test runs or fails; elsewhere it is skipped when the tools are missing.
"""

from __future__ import annotations

import itertools
import os
import re
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

import pytest

from mazelab.link.frames import ErrorCode, Frame, MsgType
from mazelab.link.messages import (
    decode_hello_reply,
    decode_move_reply,
    decode_status_reply,
    decode_trim,
)
from mazelab.link.parser import FrameParser
from mazelab.link.results import MoveOutcome
from tests.conftest import REPO_ROOT

CORE = REPO_ROOT / "hardware" / "firmware" / "core"
SCENARIOS = REPO_ROOT / "tests" / "hardware" / "core_scenarios.c"
CC = shutil.which(os.environ.get("CC", "")) or shutil.which("cc") or shutil.which("gcc")
STOP_PULSE, SPAN = 2400, 800
MOVE_LIMIT_TICKS, TO_LINE_LIMIT_TICKS, SETTLE_TICKS = 500, 200, 7
QUARTER_TICKS, HALF_TICKS = 72.57, 144.23


@dataclass(frozen=True)
class Line:
    """One trace line: outputs after a call."""

    scenario: int
    t: int
    phase: int
    left: int
    right: int
    needs: int
    tx: bytes

    def frames(self) -> list[Frame]:
        return FrameParser(expect="reply").feed(self.tx)


def parse(text: str) -> dict[int, list[Line]]:
    out: dict[int, list[Line]] = {}
    for raw in text.splitlines():
        parts = raw.split()
        if len(parts) < 6 or not parts[1].lstrip("-").isdigit():
            continue
        tx = bytes.fromhex(parts[7]) if len(parts) > 7 else b""
        s, when, phase, left, right, needs = (int(v) for v in parts[:6])
        line = Line(s, when, phase, left, right, needs, tx)
        out.setdefault(line.scenario, []).append(line)
    return out


def build_host(tmp: Path, source: Path = SCENARIOS) -> str:
    """What `source` (a program over the core) prints, built with the host's C compiler."""
    if CC is None:
        pytest.skip("no C compiler on this machine")
    binary = tmp / source.stem
    subprocess.run(
        [CC, "-std=c99", "-O2", "-fwrapv", f"-I{CORE}", "-o", str(binary), str(source)],
        check=True,
    )
    return subprocess.run([str(binary)], capture_output=True, text=True, check=True).stdout


@pytest.fixture(scope="module")
def host_trace(tmp_path_factory: pytest.TempPathFactory) -> str:
    return build_host(tmp_path_factory.mktemp("core"))


@pytest.fixture(scope="module")
def traces(host_trace: str) -> dict[int, list[Line]]:
    return parse(host_trace)


def replies(lines: list[Line]) -> list[Frame]:
    return [frame for line in lines for frame in line.frames()]


def move_reply(lines: list[Line]) -> tuple[Frame, Line]:
    for line in reversed(lines):
        for frame in line.frames():
            if frame.type == MsgType.MOVE:
                return frame, line
    raise AssertionError("the move never replied")


def wheel(line: Line) -> tuple[float, float]:
    """Servo pulses back to wheel commands in percent (forward positive on both)."""
    return (
        (line.left - STOP_PULSE) * 100 / SPAN,
        (STOP_PULSE - line.right) * 100 / SPAN,
    )


def forward_travel(lines: list[Line]) -> float:
    """Sum over control periods of the mean wheel command [percent-ticks]: an oracle for the
    distance driven, from the pulses alone."""
    total = 0.0
    for here, following in itertools.pairwise(lines):
        left, right = wheel(here)
        total += (left + right) / 2 * (following.t - here.t)
    return total


def test_free_cell_drives_at_full_speed_then_creeps_and_moves(
    traces: dict[int, list[Line]],
) -> None:
    lines = traces[1]
    reply, last = move_reply(lines)
    assert decode_move_reply(reply.payload).outcome is MoveOutcome.MOVED
    commands = {wheel(line) for line in lines}
    assert (100.0, 100.0) in commands, f"no full-speed drive (pulses 3200/1600): {commands}"
    assert (30.0, 30.0) in commands, f"no creep to the tape: {commands}"
    centre = next(line for line in lines if line.phase == 6)
    settle = next(line for line in lines if line.t > centre.t and line.phase == 3)
    assert settle.t - centre.t == 76, "the last stretch lasts LINE_TO_CENTRE_TICKS"
    assert last.t == settle.t - 1 + SETTLE_TICKS, "the reply follows a settle of SETTLE_TICKS"


def test_blocked_by_ir_turns_nothing_and_never_drives(traces: dict[int, list[Line]]) -> None:
    lines = traces[2]
    reply, _ = move_reply(lines)
    assert decode_move_reply(reply.payload).outcome is MoveOutcome.BLOCKED
    assert all((line.left, line.right) == (STOP_PULSE, STOP_PULSE) for line in lines)


@pytest.mark.parametrize(("scenario", "where"), [(3, "approach"), (4, "last stretch")])
def test_touch_backs_off_to_the_cell_centre(
    traces: dict[int, list[Line]], scenario: int, where: str
) -> None:
    lines = traces[scenario]
    reply, _ = move_reply(lines)
    assert decode_move_reply(reply.payload).outcome is MoveOutcome.BUMPED
    backing = [line for line in lines if line.phase == 7]
    assert backing, f"no back-off after a touch in the {where}"
    net = forward_travel(lines)
    assert abs(net) <= 50, f"touch in the {where}: ends {net / 100:.2f} ticks off the centre"


def test_watchdog_ends_a_move_that_runs_too_long(traces: dict[int, list[Line]]) -> None:
    lines = traces[5]
    reply, last = move_reply(lines)
    assert decode_move_reply(reply.payload).outcome is MoveOutcome.TIMEOUT
    assert last.t == MOVE_LIMIT_TICKS + 1
    assert (last.left, last.right) == (STOP_PULSE, STOP_PULSE), "motors on after the watchdog"
    assert any(line.phase == 7 for line in lines), "the watchdog should hit during the back-off"


def test_no_tape_stops_at_the_to_line_limit(traces: dict[int, list[Line]]) -> None:
    lines = traces[6]
    reply, last = move_reply(lines)
    assert decode_move_reply(reply.payload).outcome is MoveOutcome.TIMEOUT
    drive_start = next(line.t for line in lines if line.phase == 5) - 1
    assert last.t - drive_start == TO_LINE_LIMIT_TICKS + 1


def test_stop_mid_move_aborts_it_and_is_acknowledged(traces: dict[int, list[Line]]) -> None:
    lines = traces[7]
    frames = replies(lines)
    kinds = [f.type for f in frames]
    assert MsgType.BUSY not in kinds, f"STOP mid-move got BUSY: {kinds}"
    assert MsgType.MOVE not in kinds, "an aborted move must not reply"
    stops = [f for f in frames if f.type == MsgType.STOP]
    assert len(stops) == 2, "the STOP and its retry are both acknowledged"
    assert stops[0] == stops[1], "the retried STOP gets the cached acknowledgement"
    stopped = next(line for line in lines if line.frames() and line.frames()[0] == stops[0])
    assert (stopped.left, stopped.right) == (STOP_PULSE, STOP_PULSE)
    status = decode_status_reply(next(f for f in frames if f.type == MsgType.STATUS).payload)
    assert status.moves == 0
    assert not status.busy


def test_retried_move_is_answered_from_the_cache_and_runs_once(
    traces: dict[int, list[Line]],
) -> None:
    frames = replies(traces[8])
    busy = [f for f in frames if f.type == MsgType.BUSY]
    assert busy, "a retry during the move gets BUSY"
    assert busy[0].payload == bytes([5]), "BUSY names the running move's sequence number"
    moves = [f for f in frames if f.type == MsgType.MOVE]
    assert len(moves) == 2, "the reply, and the cached reply to the retry"
    assert moves[0] == moves[1]
    status = decode_status_reply(next(f for f in frames if f.type == MsgType.STATUS).payload)
    assert status.moves == 1, "a retried MOVE must never run twice"


def test_any_frame_during_a_move_gets_busy_and_the_move_reply_stays_its_own(
    traces: dict[int, list[Line]],
) -> None:
    frames = replies(traces[9])
    busy = next(f for f in frames if f.type == MsgType.BUSY)
    assert busy.payload == bytes([8])
    moves = [f for f in frames if f.type == MsgType.MOVE]
    assert [f.seq for f in moves] == [8, 8], (
        "the move's reply is keyed on the move, not on the SENSE"
    )
    assert decode_move_reply(moves[0].payload).command_id == 21
    assert moves[0] == moves[1], "the retried MOVE after a SENSE mid-move gets the move's reply"
    sense = [f for f in frames if f.type == MsgType.SENSE]
    assert len(sense) == 1, "the SENSE answered BUSY runs when retried after the move"


def test_nothing_but_hello_before_hello_and_after_a_reboot(
    traces: dict[int, list[Line]],
) -> None:
    frames = replies(traces[10])
    errors = [f.payload[0] for f in frames if f.type == MsgType.ERROR]
    assert errors == [ErrorCode.NEED_HELLO, ErrorCode.VERSION_MISMATCH, ErrorCode.NEED_HELLO]
    hellos = [decode_hello_reply(f.payload) for f in frames if f.type == MsgType.HELLO]
    assert [h.boot_id for h in hellos] == [0x0101, 0x0202], "a reboot draws a new boot id"
    assert hellos[0].firmware == "mazefw-c8-T"


def test_garbage_and_half_frames_between_commands_are_dropped(host_trace: str) -> None:
    lines = parse(host_trace)[11]
    kinds = [f.type for f in replies(lines)]
    assert kinds == [MsgType.HELLO, MsgType.SENSE, MsgType.ERROR], kinds
    stats = re.search(r"^11 stats (\d+) (\d+) (\d+)$", host_trace, re.MULTILINE)
    assert stats is not None
    frames, crc_errors, length_errors = (int(v) for v in stats.groups())
    assert (frames, crc_errors, length_errors) == (4, 1, 1)


def test_timed_turns_carry_the_fraction_of_a_tick(traces: dict[int, list[Line]]) -> None:
    lines = traces[12]
    turns: list[int] = []
    start = None
    for line in lines:
        if line.phase == 2 and start is None:
            start = line.t - 1
        if line.phase == 3 and start is not None:
            turns.append(line.t - start - 1)
            start = None
    quarters = [n for n in turns if n < 100]
    halves = [n for n in turns if n > 100]
    assert len(quarters) == 6, turns
    assert len(halves) == 2, turns
    assert set(quarters) == {72, 73}, "quarter turns alternate around 72.57 ticks"
    assert abs(sum(quarters) - QUARTER_TICKS * len(quarters)) < 1.0, quarters
    assert abs(sum(halves) - HALF_TICKS * len(halves)) < 1.0, halves


def test_one_sided_tape_squares_up_for_the_limit_then_drives_on(
    traces: dict[int, list[Line]],
) -> None:
    lines = traces[12]
    squaring = [line for line in lines if wheel(line) == (0.0, 30.0)]
    assert squaring, "with the tape under the left sensor only, the right wheel creeps alone"
    outcomes = [decode_move_reply(f.payload).outcome for f in replies(lines) if f.type == 3]
    assert outcomes.count(MoveOutcome.MOVED) == 8, outcomes


def test_straight_moves_trim_the_faster_servo_from_their_squarings(
    traces: dict[int, list[Line]],
) -> None:
    """Scenario 15: N, N (the right sensor 3 periods late), E (a turn: no lesson), E, E (the
    left 5 late), then E six times (the right 8 late): each straight squaring of n periods
    moves the trim by 2n per mille (up to 60), and every straight drive after it slows one
    servo by the trim: the left for a trim > 0, the right for one < 0."""
    lines = traces[15]
    stretches, run = [], []  # the last stretch's pulses, one per move
    for line in lines:
        if line.phase == 6:
            run.append((line.left, line.right))
        elif run:
            stretches.append(run[0])
            run = []
    # +2*3 twice, no lesson, -2*5 twice, +2*8 until the limit
    trims = [6, 12, 12, 2, -8, 8, 24, 40, 56, 60, 60]

    def pulses(trim: int) -> tuple[int, int]:
        left = right = 100 * SPAN
        if trim > 0:
            left = left * (1000 - trim) // 1000
        else:
            right = right * (1000 + trim) // 1000
        return STOP_PULSE + left // 100, STOP_PULSE - right // 100

    assert stretches == [pulses(trim) for trim in trims], (
        f"last stretches' pulses {stretches}, expected from the trims {trims}"
    )
    outcomes = [decode_move_reply(f.payload).outcome for f in replies(lines) if f.type == 3]
    assert outcomes == [MoveOutcome.MOVED] * 11, outcomes
    status = decode_status_reply(
        next(f for f in replies(lines) if f.type == MsgType.STATUS).payload
    )
    assert status.trim_per_mille == 60, f"STATUS after them reports the trim: {status}"
    assert status.moves == 11, f"STATUS after them: {status}"


def test_a_snapshot_mid_move_restores_the_same_run(traces: dict[int, list[Line]]) -> None:
    restored = [(ln.t, ln.phase, ln.left, ln.right, ln.needs, ln.tx) for ln in traces[13]]
    straight = [(ln.t, ln.phase, ln.left, ln.right, ln.needs, ln.tx) for ln in traces[14]]
    assert restored == straight


def run_on_avr(source: Path, tmp: Path) -> list[str]:
    """The lines `source` (a program over the core) prints, built with avr-gcc for an
    ATmega1284P (16-bit int) and run in simavr; skipped (failed under MAZELAB_REQUIRE_AVR)
    without them."""
    avr_gcc, simavr = shutil.which("avr-gcc"), shutil.which("simavr")
    if avr_gcc is None or simavr is None:
        if os.environ.get("MAZELAB_REQUIRE_AVR"):
            pytest.fail("MAZELAB_REQUIRE_AVR is set but avr-gcc or simavr is missing")
        pytest.skip(
            "avr-gcc and simavr are not installed (apt-get install gcc-avr avr-libc simavr)"
        )
    elf = tmp / f"{source.stem}.elf"
    subprocess.run(
        [avr_gcc, "-mmcu=atmega1284p", "-Os", "-fwrapv", "-std=gnu99", f"-I{CORE}",
         "-o", str(elf), str(source)],
        check=True,
    )  # fmt: skip
    done = subprocess.run(
        [simavr, "-m", "atmega1284p", "-f", "16000000", str(elf)],
        capture_output=True, text=True, timeout=300, check=False,
    )  # fmt: skip
    printed = []
    for raw in (done.stdout + done.stderr).splitlines():  # simavr marks UART lines with colour
        text = re.sub(r"\x1b\[[0-9;]*m", "", raw).rstrip(".")
        if text and not text.startswith("Loaded"):
            printed.append(text)
    return printed


def test_the_trace_is_identical_under_16_bit_int(host_trace: str, tmp_path: Path) -> None:
    printed = run_on_avr(SCENARIOS, tmp_path)
    expected = host_trace.splitlines()
    assert printed[-1:] == ["end"], f"the AVR run did not finish: {printed[-3:]}"
    for k, (avr, host) in enumerate(zip(printed, expected, strict=True)):
        assert avr == host, f"line {k}: 16-bit AVR printed {avr!r}, the host {host!r}"


def test_the_trim_a_platform_keeps_comes_back_only_with_its_word(
    traces: dict[int, list[Line]], host_trace: str
) -> None:
    kept = [int(v.split()[2]) for v in host_trace.splitlines() if v.startswith("16 kept ")]
    assert kept == [60, -25, 0, 0, 0], (
        f"trims after the five boots {kept}: expected the learned 60 and -25 with their words "
        "taken back, and another word, 200 (past the limit) and zeroed memory refused"
    )
    lines = traces[16]
    statuses = [
        decode_status_reply(f.payload).trim_per_mille
        for f in replies(lines)
        if f.type == MsgType.STATUS
    ]
    assert statuses == kept, f"STATUS after each boot reports {statuses}, the core holds {kept}"
    stretch = next(line for line in lines if line.phase == 6)
    assert (stretch.left, stretch.right) == (STOP_PULSE + 752, STOP_PULSE - 800), (
        f"the first move after the boot that kept 60 drives {stretch}: the left servo should "
        "be slowed by 6%"
    )


def test_trim_sets_the_trim_within_its_limit_and_a_move_drives_with_it(
    traces: dict[int, list[Line]],
) -> None:
    """Scenario 17: TRIM 25, STATUS, TRIM -60, then 61, -61 and a two-byte payload (each
    refused), TRIM 30, a straight move on it with a TRIM during the move (BUSY), TRIM 0 and
    STATUS."""
    lines = traces[17]
    answered = [f for f in replies(lines) if f.type != MsgType.HELLO]
    kinds = [(MsgType(f.type).name, f.seq) for f in answered]
    assert kinds == [("TRIM", 2), ("STATUS", 3), ("TRIM", 4), ("ERROR", 5), ("ERROR", 6),
                     ("ERROR", 7), ("TRIM", 8), ("BUSY", 10), ("MOVE", 9), ("TRIM", 11),
                     ("STATUS", 12)], kinds  # fmt: skip
    trims = [decode_trim(f.payload) for f in answered if f.type == MsgType.TRIM]
    assert trims == [25, -60, 30, 0], f"each TRIM reply holds the trim set: {trims}"
    errors = [f.payload[0] for f in answered if f.type == MsgType.ERROR]
    assert errors == [ErrorCode.BAD_PAYLOAD] * 3, "past the limit either way, or two bytes"
    statuses = [decode_status_reply(f.payload).trim_per_mille for f in answered
                if f.type == MsgType.STATUS]  # fmt: skip
    assert statuses == [25, 0], statuses
    assert decode_move_reply(answered[8].payload).outcome is MoveOutcome.MOVED
    stretch = next(line for line in lines if line.phase == 6)
    assert (stretch.left, stretch.right) == (STOP_PULSE + 776, STOP_PULSE - 800), (
        f"the move after TRIM 30 drives {stretch}: the left servo should be slowed by 3%"
    )


def test_status_reports_the_control_periods_its_platform_timed(
    traces: dict[int, list[Line]], host_trace: str
) -> None:
    """Scenario 23's platform tells the core each period's start, 10 ms apart but once 25:
    STATUS gives their mean (in tenths, rounded down) and the longest; a platform that
    tells it nothing (every other scenario, and the twin) gets "not timed"."""
    told = next(ln for ln in host_trace.splitlines() if ln.startswith("23 timed "))
    counted = int(told.split()[2]) - 1  # the first began before any period of the move
    total_ms = 10 * (counted - 1) + 25
    frames = [f for f in replies(traces[23]) if f.type == MsgType.STATUS]
    status = decode_status_reply(frames[-1].payload)
    assert status.period_longest_ms == 25, f"the longest period: {status}"
    assert status.period_mean_ms == total_ms * 10 // counted / 10, (
        f"{counted} periods, {total_ms} ms in all: {status}"
    )
    untimed = [
        decode_status_reply(f.payload)
        for scenario, lines in traces.items() if scenario != 23
        for f in replies(lines) if f.type == MsgType.STATUS
    ]  # fmt: skip
    assert untimed, "other scenarios ask for STATUS too"
    assert all(s.period_mean_ms is None and s.period_longest_ms is None for s in untimed), untimed
