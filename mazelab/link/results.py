"""What the robot reports, shared by the protocol, the robot client and every firmware."""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

from mazelab.directions import Direction


class MoveOutcome(IntEnum):
    """How a MOVE ended."""

    MOVED = 0  # drove one cell
    BLOCKED = 1  # the front IR saw an obstacle; the robot turned but did not drive
    BUMPED = 2  # the touch sensor closed; the robot backed off to where it started
    TIMEOUT = 3  # the command ran past its time limit (e.g. no line found); motors stopped


@dataclass(frozen=True)
class Readings:
    """One full sensor reading. IR sensors are relative to the heading: front, right, back, left."""

    ir_counts: tuple[int, int, int, int]
    ir_detected: tuple[bool, bool, bool, bool]
    line_counts: tuple[int, int, int]
    line_detected: tuple[bool, bool, bool]
    touch: bool
    heading: Direction

    def blocked(self) -> tuple[bool, bool, bool, bool]:
        """Which compass directions (N, E, S, W) the IR sensors see blocked."""
        out = [False] * 4
        for k, detected in enumerate(self.ir_detected):
            out[self.heading.turned(k)] = detected
        return (out[0], out[1], out[2], out[3])


@dataclass(frozen=True)
class MoveResult:
    """The outcome of one MOVE and the readings taken after it."""

    outcome: MoveOutcome
    readings: Readings
    duration_s: float
