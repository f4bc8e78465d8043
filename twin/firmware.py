"""The robot's firmware as the twin runs it: motion primitives on the sensors, virtual clock.

It is the same program as hardware/firmware/ (turn in place by time, drive until the line
sensor finds the tape, square up on it, drive on to the cell centre; stop on touch and back
off; a watchdog on every command). It never reads the true pose: drift, slip and missed
lines happen here as in the lab.
"""

from __future__ import annotations

import logging
from collections.abc import Generator
from dataclasses import dataclass
from typing import TypeVar

from mazelab.directions import Direction
from mazelab.link.results import MoveOutcome, MoveResult, Readings
from twin.params import FirmwareParams
from twin.world import RobotIO

log = logging.getLogger(__name__)
FIRMWARE_NAME = "mazelab-twin"
SQUARE_LIMIT_S = 0.6


@dataclass
class FirmwareCounters:
    """What the firmware did since boot."""

    moves: int = 0
    blocked: int = 0
    bumped: int = 0
    timeouts: int = 0
    squarings: int = 0


class _Watchdog(Exception):
    """A command ran past its time limit."""


Steps = Generator[None, None, MoveOutcome]
"""A motion primitive: yields after every control tick, returns how it ended."""


T = TypeVar("T")


def run_to_end(steps: Generator[None, None, T]) -> T:
    """Drive a generator of control ticks to its end and return its result."""
    while True:
        try:
            next(steps)
        except StopIteration as done:
            result: T = done.value
            return result


class SimulatedFirmware:
    """Motion primitives and sensing over a `RobotIO`; believes it starts facing north."""

    def __init__(
        self, io: RobotIO, params: FirmwareParams, heading: Direction = Direction.N
    ) -> None:
        self.io = io
        self.params = params
        self.heading = heading
        self.counters = FirmwareCounters()
        self._deadline_s = float("inf")
        self._turn_carry = {1: 0.0, 2: 0.0}

    # -- commands ------------------------------------------------------------------------
    def sense(self) -> Readings:
        """Read every sensor; IR relative to the believed heading."""
        ir = self.io.ir()
        line = self.io.line()
        return Readings(
            ir.counts, ir.detected, line.counts, line.detected, self.io.touch(), self.heading
        )

    def stop(self) -> None:
        """Motors off."""
        self.io.set_wheels(0.0, 0.0)

    def move(self, direction: Direction) -> MoveResult:
        """Turn to `direction`, check the front IR, drive one cell; report how it ended."""
        return run_to_end(self.move_steps(direction))

    def turn(self, direction: Direction) -> None:
        """Only turn in place to face `direction` (the user-interface mode's turn)."""
        self._deadline_s = self.io.now_s() + self.params.move_time_limit_s
        try:
            run_to_end(self._turn_to(direction))
        except _Watchdog:
            self.stop()
        self._deadline_s = float("inf")

    def move_steps(self, direction: Direction) -> Generator[None, None, MoveResult]:
        """`move` as a generator that yields after every control tick (for the link server)."""
        started = self.io.now_s()
        self._deadline_s = started + self.params.move_time_limit_s
        self.counters.moves += 1
        try:
            yield from self._turn_to(direction)
            if self.io.ir().detected[0]:
                outcome = MoveOutcome.BLOCKED
                self.counters.blocked += 1
            else:
                outcome = yield from self._drive_one_cell()
        except _Watchdog:
            self.stop()
            outcome = MoveOutcome.TIMEOUT
        if outcome is MoveOutcome.TIMEOUT:
            self.counters.timeouts += 1
        self._deadline_s = float("inf")
        return MoveResult(outcome, self.sense(), self.io.now_s() - started)

    # -- primitives ----------------------------------------------------------------------
    def _tick(self) -> Generator[None, None, None]:
        self.io.tick()
        if self.io.now_s() > self._deadline_s:
            raise _Watchdog
        yield

    def _settle(self) -> Generator[None, None, None]:
        self.stop()
        for _ in range(self.params.settle_ticks):
            yield from self._tick()

    def _turn_to(self, direction: Direction) -> Generator[None, None, None]:
        quarters = (int(direction) - int(self.heading)) % 4
        if quarters == 0:
            return
        self.io.begin_motion()
        clockwise = quarters != 3
        turns = 2 if quarters == 2 else 1
        u = self.params.turn_command if clockwise else -self.params.turn_command
        self.io.set_wheels(u, -u)
        seconds = (
            self.params.turn_time_half_s if turns == 2 else self.params.turn_time_per_quarter_s
        )
        # error diffusion: the fraction of a tick left over is carried to the next turn, so
        # timed turns have no bias however many there are in a row
        exact = seconds / self.io.tick_s + self._turn_carry[turns]
        ticks = round(exact)
        self._turn_carry[turns] = exact - ticks
        for _ in range(ticks):
            yield from self._tick()
        self.heading = direction
        yield from self._settle()

    def _drive_one_cell(self) -> Steps:
        """Drive to the tape, square up on it, drive on to the next cell centre."""
        prm = self.params
        self.io.begin_motion()
        u = prm.drive_command
        left_cmd = right_cmd = u
        self.io.set_wheels(u, u)
        progress = 0.0  # forward travel in units of full-command ticks, for backing off
        streak = [0, 0, 0]
        latched = [False, False, False]
        line_start_s = self.io.now_s()
        square_start_s: float | None = None
        remaining_ticks: int | None = None
        fast_ticks = round(prm.approach_fast_m / prm.drive_speed_m_per_s / self.io.tick_s)
        while True:
            yield from self._tick()
            progress += (left_cmd + right_cmd) / 2
            if self.io.touch():
                self.counters.bumped += 1
                yield from self._back_off(progress)
                return MoveOutcome.BUMPED
            if remaining_ticks is not None:
                remaining_ticks -= 1
                if remaining_ticks <= 0:
                    yield from self._settle()
                    return MoveOutcome.MOVED
                continue
            now = self.io.now_s()
            if now - line_start_s > prm.to_line_limit_s:
                self.stop()
                return MoveOutcome.TIMEOUT
            for i, seen in enumerate(self.io.line().detected):
                streak[i] = streak[i] + 1 if seen else 0
                latched[i] = latched[i] or streak[i] >= prm.debounce_ticks
            on_left, on_right = latched[0], latched[2]
            if square_start_s is None and (on_left or on_right):
                square_start_s = now
                if not (on_left and on_right):
                    self.counters.squarings += 1
            if square_start_s is not None:
                # Each wheel stops where its own sensor found the tape's leading edge; the
                # other creeps on until its sensor finds it too: the robot ends square to it.
                if (on_left and on_right) or now - square_start_s > SQUARE_LIMIT_S:
                    left_cmd = right_cmd = u
                    self.io.set_wheels(u, u)
                    remaining_ticks = max(
                        1, round(prm.line_to_centre_m / prm.drive_speed_m_per_s / self.io.tick_s)
                    )
                    continue
                left_cmd = 0.0 if on_left else prm.square_command
                right_cmd = 0.0 if on_right else prm.square_command
                self.io.set_wheels(left_cmd, right_cmd)
                continue
            fast_ticks -= 1
            if fast_ticks == 0:  # close to the tape: creep, so squaring can resolve it
                left_cmd = right_cmd = prm.creep_command
                self.io.set_wheels(left_cmd, right_cmd)

    def _back_off(self, progress: float) -> Generator[None, None, None]:
        u = self.params.drive_command
        self.io.set_wheels(-u, -u)
        for _ in range(max(0, round(progress / u))):
            yield from self._tick()
        yield from self._settle()
