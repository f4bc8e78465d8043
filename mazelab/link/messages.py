"""The protocol's message payloads: HELLO, MOVE, readings, move outcome, STATUS, TRIM and
ALIGN, each with its encoder and decoder. Pure, no I/O; the frames around them are in `protocol`."""

from __future__ import annotations

import re
from dataclasses import dataclass

from mazelab.directions import Direction
from mazelab.link.frames import MAX_PAYLOAD, PROTOCOL_VERSION
from mazelab.link.results import AlignOutcome, MoveOutcome, Readings


@dataclass(frozen=True)
class HelloReply:
    """The robot's answer to HELLO."""

    version: int
    boot_id: int
    firmware: str


def core_version(firmware: str | None) -> int | None:
    """The C core's version in a HELLO reply's firmware name (`mazefw-c7-T`: 7); None for a
    name of another firmware."""
    found = re.fullmatch(r"mazefw-c(\d+)-\w", firmware or "")
    return None if found is None else int(found.group(1))


def hello_payload(version: int = PROTOCOL_VERSION) -> bytes:
    """HELLO request: the host's protocol version."""
    return bytes([version])


def encode_hello_reply(reply: HelloReply) -> bytes:
    """HELLO reply payload: version, boot id (16 bits), firmware name (ASCII, ≤ 13 bytes)."""
    name = reply.firmware.encode("ascii")[: MAX_PAYLOAD - 3]
    return bytes([reply.version, reply.boot_id >> 8 & 0xFF, reply.boot_id & 0xFF]) + name


def decode_hello_reply(payload: bytes) -> HelloReply:
    """Inverse of `encode_hello_reply`."""
    _need(payload, 3, "HELLO reply")
    return HelloReply(
        payload[0], payload[1] << 8 | payload[2], payload[3:].decode("ascii", "replace")
    )


def move_payload(direction: Direction, command_id: int) -> bytes:
    """MOVE request: direction (0 N .. 3 W) and the command id."""
    return bytes([int(direction), command_id & 0xFF])


def decode_move_request(payload: bytes) -> tuple[Direction, int]:
    """(direction, command id) of a MOVE request; ValueError if malformed."""
    if len(payload) != 2 or payload[0] > 3:
        raise ValueError(f"bad MOVE payload {payload.hex()}")
    return Direction(payload[0]), payload[1]


def _bits(flags: tuple[bool, ...]) -> int:
    value = 0
    for k, flag in enumerate(flags):
        value |= int(flag) << k
    return value


def _unbits(value: int, count: int) -> tuple[bool, ...]:
    return tuple(bool(value >> k & 1) for k in range(count))


def encode_readings(readings: Readings) -> bytes:
    """SENSE reply payload (9 bytes): IR counts ×4, line counts ×3, flag bits, heading.

    Flag bits: 0-3 IR detected (front, right, back, left), 4-6 line detected (left, middle,
    right), 7 touch.
    """
    bits = (
        _bits(readings.ir_detected) | _bits(readings.line_detected) << 4 | int(readings.touch) << 7
    )
    return bytes([*readings.ir_counts, *readings.line_counts, bits, int(readings.heading)])


def decode_readings(payload: bytes) -> Readings:
    """Inverse of `encode_readings`."""
    _need(payload, 9, "SENSE reply", exact=True)
    ir, line, bits, heading = payload[0:4], payload[4:7], payload[7], payload[8]
    det = _unbits(bits, 8)
    return Readings(
        (ir[0], ir[1], ir[2], ir[3]),
        (det[0], det[1], det[2], det[3]),
        (line[0], line[1], line[2]),
        (det[4], det[5], det[6]),
        det[7],
        Direction(heading & 0x03),
    )


@dataclass(frozen=True)
class MoveReply:
    """A MOVE reply: the command it answers, how it ended, what the sensors see after it."""

    command_id: int
    outcome: MoveOutcome
    heading: Direction
    ir_detected: tuple[bool, bool, bool, bool]
    line_detected: tuple[bool, bool, bool]
    touch: bool

    @classmethod
    def of(cls, command_id: int, outcome: MoveOutcome, readings: Readings) -> MoveReply:
        """The reply that carries `readings` (detections only, no counts)."""
        return cls(
            command_id,
            outcome,
            readings.heading,
            readings.ir_detected,
            readings.line_detected,
            readings.touch,
        )

    def readings(self) -> Readings:
        """The detections as Readings (counts read 0: a SENSE gives them)."""
        return Readings(
            (0, 0, 0, 0), self.ir_detected, (0, 0, 0), self.line_detected, self.touch, self.heading
        )


def encode_move_reply(reply: MoveReply) -> bytes:
    """MOVE reply payload (3 bytes): command id, outcome | heading << 4, detection bits.

    Detection bits as in SENSE: 0-3 IR, 4-6 line, 7 touch. Counts are left out to keep the
    exchange short on a 300-baud line (a SENSE carries them); the loop needs only these.
    """
    bits = _bits(reply.ir_detected) | _bits(reply.line_detected) << 4 | int(reply.touch) << 7
    return bytes([reply.command_id & 0xFF, int(reply.outcome) | int(reply.heading) << 4, bits])


def decode_move_reply(payload: bytes) -> MoveReply:
    """Inverse of `encode_move_reply`."""
    _need(payload, 3, "MOVE reply", exact=True)
    if not MoveOutcome.known(payload[1] & 0x0F):
        raise ValueError(f"MOVE reply with unknown outcome {payload[1] & 0x0F}")
    return _motion_reply(payload, MoveOutcome(payload[1] & 0x0F))


def _motion_reply(payload: bytes, outcome: MoveOutcome) -> MoveReply:
    det = _unbits(payload[2], 8)
    return MoveReply(
        payload[0],
        outcome,
        Direction(payload[1] >> 4 & 0x03),
        (det[0], det[1], det[2], det[3]),
        (det[4], det[5], det[6]),
        det[7],
    )


def align_payload(command_id: int) -> bytes:
    """ALIGN request payload (1 byte): the command id its reply echoes."""
    return bytes([command_id & 0xFF])


def decode_align_reply(payload: bytes) -> tuple[AlignOutcome, MoveReply]:
    """An ALIGN reply: a MOVE reply's 3 bytes, with an ALIGN's outcome (the MoveReply's
    outcome field holds the same code as a MoveOutcome)."""
    _need(payload, 3, "ALIGN reply", exact=True)
    if not AlignOutcome.known(payload[1] & 0x0F):
        raise ValueError(f"ALIGN reply with unknown outcome {payload[1] & 0x0F}")
    return AlignOutcome(payload[1] & 0x0F), _motion_reply(payload, MoveOutcome(payload[1] & 0x0F))


@dataclass(frozen=True)
class StatusReply:
    """STATUS: busy, the last command id seen, moves since boot, the servo trim the firmware
    has learned [per mille of speed: > 0 slows the left servo, < 0 the right; None from
    firmware before c3, whose reply has no trim], and the control periods of its jobs since
    boot as its platform timed them: their mean and the longest [ms; None from firmware
    before c8, or a platform that does not time them, as the twin's, whose physics steps
    once a period]."""

    busy: bool
    last_command_id: int
    moves: int
    trim_per_mille: int | None = None
    period_mean_ms: float | None = None
    period_longest_ms: int | None = None


def encode_status_reply(reply: StatusReply) -> bytes:
    """STATUS reply payload (8 bytes; 5 without the control periods, 4 without a trim)."""
    fields = [int(reply.busy), reply.last_command_id & 0xFF, reply.moves >> 8 & 0xFF,
              reply.moves & 0xFF]  # fmt: skip
    if reply.trim_per_mille is not None:
        fields.append(reply.trim_per_mille & 0xFF)
        if reply.period_mean_ms is not None and reply.period_longest_ms is not None:
            tenths = round(reply.period_mean_ms * 10)
            fields += [min(reply.period_longest_ms, 255), tenths >> 8 & 0xFF, tenths & 0xFF]
    return bytes(fields)


CONTROL_PERIOD_MS = 10  # the firmware's TICK_MS: its timed turns and sweeps count periods


def describe_periods(reply: StatusReply) -> str:
    """The control periods as the lab reads them, e.g. "control period 10.4 ms on average,
    at most 23 ms (the firmware counts on 10)"."""
    if reply.period_mean_ms is None or reply.period_longest_ms is None:
        return "control period not timed"
    longest = f"{reply.period_longest_ms}{'+' if reply.period_longest_ms >= 255 else ''}"
    return (
        f"control period {reply.period_mean_ms:.1f} ms on average, at most {longest} ms "
        f"(the firmware counts on {CONTROL_PERIOD_MS})"
    )


def describe_trim(trim_per_mille: int | None) -> str:
    """The servo trim as the lab reads it, e.g. "servo trim 2.4% (the left servo slowed)"."""
    if trim_per_mille is None:
        return "no servo trim reported"
    if trim_per_mille == 0:
        return "servo trim 0"
    side = "left" if trim_per_mille > 0 else "right"
    return f"servo trim {abs(trim_per_mille) / 10:.1f}% (the {side} servo slowed)"


def decode_status_reply(payload: bytes) -> StatusReply:
    """Inverse of `encode_status_reply` (from firmware before c8 a 5-byte reply, without the
    control periods; before c3 a 4-byte one, without a trim either). A mean of 0: not timed."""
    if len(payload) not in (4, 5, 8):
        raise ValueError(f"STATUS reply payload has {len(payload)} bytes, expected 4, 5 or 8")
    trim = None if len(payload) == 4 else decode_trim(payload[4:5])
    tenths = payload[6] << 8 | payload[7] if len(payload) == 8 else 0
    mean, longest = (tenths / 10, payload[5]) if tenths else (None, None)
    return StatusReply(
        bool(payload[0]), payload[1], payload[2] << 8 | payload[3], trim, mean, longest
    )


TRIM_LIMIT_PER_MILLE = 60  # the firmware's TRIM_LIMIT: a trim set or learned stays within it


def trim_payload(trim_per_mille: int) -> bytes:
    """TRIM request: the servo trim to drive with [per mille], a signed byte; ValueError
    outside ±TRIM_LIMIT_PER_MILLE (the firmware refuses it too)."""
    if not -TRIM_LIMIT_PER_MILLE <= trim_per_mille <= TRIM_LIMIT_PER_MILLE:
        raise ValueError(
            f"trim {trim_per_mille} per mille (allowed: -{TRIM_LIMIT_PER_MILLE} to "
            f"{TRIM_LIMIT_PER_MILLE})"
        )
    return bytes([trim_per_mille & 0xFF])


def decode_trim(payload: bytes) -> int:
    """The signed per-mille trim of a TRIM request or reply."""
    _need(payload, 1, "TRIM", exact=True)
    return payload[0] - 256 * (payload[0] >= 128)


def _need(payload: bytes, size: int, what: str, exact: bool = False) -> None:
    if len(payload) < size or (exact and len(payload) != size):
        raise ValueError(f"{what} payload has {len(payload)} bytes, expected {size}")
