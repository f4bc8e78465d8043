"""What the robot reports, shared by the protocol, the robot client and every firmware."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from mazelab.directions import Direction
from mazelab.link.frames import WireCode
from mazelab.state_keys import by_name


class MoveOutcome(WireCode):
    """How a MOVE ended."""

    MOVED = 0  # drove one cell
    BLOCKED = 1  # the front IR saw an obstacle; the robot turned but did not drive
    BUMPED = 2  # the touch sensor closed; the robot backed off to where it started
    TIMEOUT = 3  # the command ran past its time limit (e.g. no line found); motors stopped


class AlignOutcome(WireCode):
    """How an ALIGN ended (firmware c6 on)."""

    SQUARED = 0  # turned a full turn and onto the grid's nearest way
    NO_EDGE = 1  # the front IR saw nothing change all round: left where it began
    TIMEOUT = 3  # the watchdog stopped it


REFUSALS = frozenset({MoveOutcome.BLOCKED, MoveOutcome.BUMPED})  # the robot did not go

READINGS_FIELDS = ("ir_counts", "ir_detected", "line_counts", "line_detected", "touch", "heading")


@dataclass(frozen=True)
class Readings:
    """One full sensor reading. IR sensors are relative to the heading: front, right, back, left."""

    ir_counts: tuple[int, int, int, int]
    ir_detected: tuple[bool, bool, bool, bool]
    line_counts: tuple[int, int, int]
    line_detected: tuple[bool, bool, bool]
    touch: bool
    heading: Direction

    def as_dict(self) -> dict[str, Any]:
        """The reading, JSON-ready (for checkpoints); the heading by name."""
        return {
            "ir_counts": list(self.ir_counts), "ir_detected": list(self.ir_detected),
            "line_counts": list(self.line_counts), "line_detected": list(self.line_detected),
            "touch": self.touch, "heading": self.heading.name,
        }  # fmt: skip

    @classmethod
    def from_dict(cls, data: Mapping[str, Any] | Sequence[Any]) -> Readings:
        """Inverse of `as_dict` (also 0.10.0's list, the fields in order, the heading a
        number)."""
        data = by_name(data, READINGS_FIELDS)
        ir, ir_seen = data["ir_counts"], data["ir_detected"]
        line, line_seen = data["line_counts"], data["line_detected"]
        heading = data["heading"]
        return cls(
            (int(ir[0]), int(ir[1]), int(ir[2]), int(ir[3])),
            (bool(ir_seen[0]), bool(ir_seen[1]), bool(ir_seen[2]), bool(ir_seen[3])),
            (int(line[0]), int(line[1]), int(line[2])),
            (bool(line_seen[0]), bool(line_seen[1]), bool(line_seen[2])),
            bool(data["touch"]),
            Direction[heading] if isinstance(heading, str) else Direction(int(heading)),
        )

    def blocked(self, heading_offset: int = 0) -> tuple[bool, bool, bool, bool]:
        """Which compass directions (N, E, S, W) the IR sensors see blocked — with the robot
        facing `heading_offset` quarter turns clockwise of the heading it reports."""
        out = [False] * 4
        for k, detected in enumerate(self.ir_detected):
            out[self.heading.turned(k + heading_offset)] = detected
        return (out[0], out[1], out[2], out[3])


@dataclass(frozen=True)
class MoveResult:
    """The outcome of one MOVE and the readings taken after it."""

    outcome: MoveOutcome
    readings: Readings
    duration_s: float


@dataclass(frozen=True)
class AlignResult:
    """The outcome of one ALIGN and the detections after it (its heading the new belief)."""

    outcome: AlignOutcome
    readings: Readings
    duration_s: float
