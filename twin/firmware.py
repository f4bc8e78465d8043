"""The robot's firmware as the twin runs it: motion primitives on the sensors, virtual clock.

It is the same program as hardware/firmware/ (turn in place by time, drive until the line
sensor finds the tape, square up on it, drive on to the cell centre; stop on touch and back
off; a watchdog on every command). It never reads the true pose: drift, slip and missed
lines happen here as in the lab.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

from mazelab.directions import Direction
from mazelab.robot_types import MoveOutcome, MoveResult, Readings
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
        started = self.io.now_s()
        self._deadline_s = started + self.params.move_time_limit_s
        self.counters.moves += 1
        try:
            self._turn_to(direction)
            if self.io.ir().detected[0]:
                outcome = MoveOutcome.BLOCKED
                self.counters.blocked += 1
            else:
                outcome = self._drive_one_cell()
        except _Watchdog:
            self.stop()
            outcome = MoveOutcome.TIMEOUT
        if outcome is MoveOutcome.TIMEOUT:
            self.counters.timeouts += 1
        self._deadline_s = float("inf")
        return MoveResult(outcome, self.sense(), self.io.now_s() - started)

    # -- primitives ----------------------------------------------------------------------
    def _tick(self) -> None:
        self.io.tick()
        if self.io.now_s() > self._deadline_s:
            raise _Watchdog

    def _settle(self) -> None:
        self.stop()
        for _ in range(self.params.settle_ticks):
            self._tick()

    def _turn_to(self, direction: Direction) -> None:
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
        for _ in range(round(seconds / self.io.tick_s)):
            self._tick()
        self.heading = direction
        self._settle()

    def _drive_one_cell(self) -> MoveOutcome:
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
            self._tick()
            progress += (left_cmd + right_cmd) / 2
            if self.io.touch():
                self.counters.bumped += 1
                self._back_off(progress)
                return MoveOutcome.BUMPED
            if remaining_ticks is not None:
                remaining_ticks -= 1
                if remaining_ticks <= 0:
                    self._settle()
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

    def _back_off(self, progress: float) -> None:
        u = self.params.drive_command
        self.io.set_wheels(-u, -u)
        for _ in range(max(0, round(progress / u))):
            self._tick()
        self._settle()
