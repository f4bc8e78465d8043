"""The robot command protocol: frames, messages, an incremental parser. Pure, no I/O.

Frame (both directions), see docs/protocol.md:

    0x55 0xA7 | LEN | FLAGS SEQ TYPE PAYLOAD... | CRC_HI CRC_LO

LEN counts FLAGS, SEQ, TYPE and the payload (3..MAX_LEN); the CRC-16/CCITT-FALSE covers
LEN through the payload. FLAGS: bit 0 ACK (a reply), bit 1 RETRY (a resent request),
bits 2-3 SOURCE (0 host, 1 robot).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from enum import IntEnum
from typing import Any, Literal

from mazelab.crc16 import crc16
from mazelab.directions import Direction
from mazelab.frame_repair import repair_single_erasure
from mazelab.robot_types import MoveOutcome, Readings

PREAMBLE = 0x55
SYNC = 0xA7
PROTOCOL_VERSION = 1
MAX_PAYLOAD = 16
MIN_LEN = 3
MAX_LEN = MIN_LEN + MAX_PAYLOAD
OVERHEAD_BYTES = 8  # preamble, sync, len, flags, seq, type, crc ×2
MAX_FRAME_BYTES = OVERHEAD_BYTES + MAX_PAYLOAD
FLAG_ACK = 0x01
FLAG_RETRY = 0x02
SOURCE_HOST = 0
SOURCE_ROBOT = 1


class MsgType(IntEnum):
    """Message types; replies carry the ACK flag and the request's type (or BUSY / ERROR)."""

    HELLO = 0x01
    SENSE = 0x02
    MOVE = 0x03
    STOP = 0x04
    STATUS = 0x05
    BUSY = 0x0E
    ERROR = 0x0F


class ErrorCode(IntEnum):
    """Codes carried by an ERROR reply."""

    UNKNOWN_TYPE = 1
    BAD_PAYLOAD = 2
    VERSION_MISMATCH = 3
    NEED_HELLO = 4


@dataclass(frozen=True)
class Frame:
    """One decoded frame."""

    flags: int
    seq: int
    type: int
    payload: bytes

    @property
    def is_reply(self) -> bool:
        """Whether the ACK flag is set."""
        return bool(self.flags & FLAG_ACK)

    @property
    def is_retry(self) -> bool:
        """Whether the RETRY flag is set."""
        return bool(self.flags & FLAG_RETRY)

    @property
    def source(self) -> int:
        """0 host, 1 robot."""
        return (self.flags >> 2) & 0x03


def make_flags(*, ack: bool = False, retry: bool = False, source: int = SOURCE_HOST) -> int:
    """The FLAGS byte."""
    return (FLAG_ACK if ack else 0) | (FLAG_RETRY if retry else 0) | ((source & 0x03) << 2)


def encode(frame: Frame) -> bytes:
    """The bytes of a frame on the wire."""
    if len(frame.payload) > MAX_PAYLOAD:
        raise ValueError(f"payload of {len(frame.payload)} bytes (allowed: <= {MAX_PAYLOAD})")
    for name, value in (("flags", frame.flags), ("seq", frame.seq), ("type", frame.type)):
        if not 0 <= value <= 0xFF:
            raise ValueError(f"{name} {value} does not fit a byte")
    body = bytes([MIN_LEN + len(frame.payload), frame.flags, frame.seq, frame.type]) + frame.payload
    crc = crc16(body)
    return bytes([PREAMBLE, SYNC]) + body + bytes([crc >> 8, crc & 0xFF])


def airtime_s(n_bytes: int, baud: int, bits_per_byte: int = 10) -> float:
    """Seconds that `n_bytes` take on a serial line (start, 8 data, stop bits by default)."""
    return n_bytes * bits_per_byte / baud


@dataclass
class ParserStats:
    """What the parser accepted, repaired and threw away."""

    frames: int = 0
    repaired: int = 0
    crc_errors: int = 0
    length_errors: int = 0
    discarded_bytes: int = 0


class FrameParser:
    """Feed byte chunks of any size; get complete, CRC-checked frames out.

    A bad sync byte resumes the search at that byte; an out-of-range length is rejected before
    anything is buffered; a frame whose CRC fails is dropped and the search resumes at the
    byte after its preamble, so a real frame hidden inside garbage is still found. The buffer
    never holds more than one maximal frame. Call `flush()` when the line has gone quiet: a
    burst that is exactly one byte short of a frame is repaired if the CRC allows one answer.
    """

    def __init__(self, expect: Role | None = None) -> None:
        self.stats = ParserStats()
        self.expect = expect
        self._buffer = bytearray()
        self._need = 0
        self._residue = bytearray()  # bytes since the last accepted frame, for repair

    @property
    def buffered(self) -> int:
        """Bytes held for an incomplete frame."""
        return len(self._buffer)

    @property
    def residue(self) -> int:
        """Bytes seen since the last accepted frame (what `flush` may repair)."""
        return len(self._residue)

    def feed(self, data: bytes | bytearray) -> list[Frame]:
        """Consume `data`; return the frames it completed, in order."""
        frames: list[Frame] = []
        pending = deque((byte, True) for byte in data)
        while pending:
            byte, original = pending.popleft()
            if original:
                self._residue.append(byte)
                if len(self._residue) > MAX_FRAME_BYTES:
                    del self._residue[0]
            rescan = self._step(byte, frames)
            if rescan:
                pending.extendleft((b, False) for b in reversed(rescan))
        return frames

    def _step(self, byte: int, frames: list[Frame]) -> bytes:
        """Advance the state machine by one byte; returns bytes to scan again."""
        buf = self._buffer
        if len(buf) < 3:
            return self._header(byte)
        buf.append(byte)
        if len(buf) < self._need:
            return b""
        raw = bytes(buf)
        buf.clear()
        if crc16(raw[2:-2]) != (raw[-2] << 8 | raw[-1]):
            self.stats.crc_errors += 1
            self.stats.discarded_bytes += 1
            return raw[1:]
        frames.append(self._accept(raw))
        return b""

    def _header(self, byte: int) -> bytes:
        """Preamble, sync and length: the part of a frame that is checked before buffering."""
        buf = self._buffer
        if not buf:
            if byte == PREAMBLE:
                buf.append(byte)
            else:
                self.stats.discarded_bytes += 1
        elif len(buf) == 1:
            if byte == SYNC:
                buf.append(byte)
            elif byte != PREAMBLE:
                self.stats.discarded_bytes += 2
                buf.clear()
            else:
                self.stats.discarded_bytes += 1  # the old preamble; this one may start a frame
        elif MIN_LEN <= byte <= MAX_LEN:
            buf.append(byte)
            self._need = 3 + byte + 2
        else:
            self.stats.length_errors += 1
            self.stats.discarded_bytes += 2
            buf.clear()
            return bytes([byte])  # the length byte itself may be a preamble
        return b""

    def _accept(self, raw: bytes) -> Frame:
        self.stats.frames += 1
        self._residue.clear()
        return _frame_of(raw)

    def state_dict(self) -> dict[str, Any]:
        """The parser's state, JSON-ready (for checkpoints)."""
        s = self.stats
        return {
            "buffer": list(self._buffer),
            "need": self._need,
            "residue": list(self._residue),
            "stats": [s.frames, s.repaired, s.crc_errors, s.length_errors, s.discarded_bytes],
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Inverse of `state_dict`."""
        self._buffer = bytearray(state["buffer"])
        self._need = int(state["need"])
        self._residue = bytearray(state["residue"])
        self.stats = ParserStats(*(int(v) for v in state["stats"]))

    def flush(self) -> list[Frame]:
        """The line went quiet: try to repair the trailing burst, then start afresh."""
        residue = bytes(self._residue)
        self._buffer.clear()
        self._residue.clear()
        if self.expect is None:
            return []
        repaired = set()
        for size in range(OVERHEAD_BYTES, MAX_FRAME_BYTES + 1):
            start = len(residue) - size + 1
            # a frame that lost one byte still starts with its preamble, or with its sync
            if start >= 0 and residue[start] in (PREAMBLE, SYNC):
                raw = repair_single_erasure(residue[start:], MIN_LEN, MAX_LEN)
                if raw is not None and plausible(_frame_of(raw), self.expect):
                    repaired.add(raw)
        if len(repaired) != 1:
            return []
        self.stats.repaired += 1
        return [self._accept(repaired.pop())]


def _frame_of(raw: bytes) -> Frame:
    return Frame(flags=raw[3], seq=raw[4], type=raw[5], payload=raw[6:-2])


Role = Literal["request", "reply"]
_REQUEST_SIZES = {
    MsgType.SENSE: 0,
    MsgType.MOVE: 2,
    MsgType.STOP: 0,
    MsgType.STATUS: 0,
    MsgType.HELLO: 1,
}
_REPLY_SIZES = {
    MsgType.SENSE: 9,
    MsgType.MOVE: 3,
    MsgType.STOP: 0,
    MsgType.STATUS: 4,
    MsgType.BUSY: 1,
    MsgType.ERROR: 1,
}


def plausible(frame: Frame, role: Role) -> bool:
    """Whether a frame is exactly what a receiver of `role` frames expects to see.

    Requests: flags 0 or RETRY from the host; replies: ACK from the robot, never RETRY. The
    type must be known and the payload exactly that type's size, with its fields in range.
    HELLO replies (their length varies) are never vouched for. Used to vet repaired frames,
    which the CRC alone checks with only 8 bits.
    """
    return _plausible_request(frame) if role == "request" else _plausible_reply(frame)


def _plausible_request(frame: Frame) -> bool:
    payload = frame.payload
    if frame.flags not in (make_flags(), make_flags(retry=True)):
        return False
    if _REQUEST_SIZES.get(frame.type) != len(payload):  # type: ignore[call-overload]
        return False
    if frame.type == MsgType.MOVE:
        return payload[0] <= 3
    return frame.type != MsgType.HELLO or payload[0] == PROTOCOL_VERSION


def _plausible_reply(frame: Frame) -> bool:
    payload = frame.payload
    if frame.flags != make_flags(ack=True, source=SOURCE_ROBOT):
        return False
    if _REPLY_SIZES.get(frame.type) != len(payload):  # type: ignore[call-overload]
        return False
    checks = {
        MsgType.SENSE: lambda: payload[8] <= 3,
        MsgType.MOVE: lambda: payload[1] & 0x0F <= 3 and payload[1] >> 6 == 0,
        MsgType.STATUS: lambda: payload[0] <= 1,
        MsgType.ERROR: lambda: payload[0] in ErrorCode._value2member_map_,
    }
    check = checks.get(MsgType(frame.type))
    return check is None or bool(check())


# -- messages ----------------------------------------------------------------------------


@dataclass(frozen=True)
class HelloReply:
    """The robot's answer to HELLO."""

    version: int
    boot_id: int
    firmware: str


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
    exchange short on a 300-baud line; the loop's SENSE carries them.
    """
    bits = _bits(reply.ir_detected) | _bits(reply.line_detected) << 4 | int(reply.touch) << 7
    return bytes([reply.command_id & 0xFF, int(reply.outcome) | int(reply.heading) << 4, bits])


def decode_move_reply(payload: bytes) -> MoveReply:
    """Inverse of `encode_move_reply`."""
    _need(payload, 3, "MOVE reply", exact=True)
    det = _unbits(payload[2], 8)
    if payload[1] & 0x0F not in MoveOutcome._value2member_map_:
        raise ValueError(f"MOVE reply with unknown outcome {payload[1] & 0x0F}")
    return MoveReply(
        payload[0],
        MoveOutcome(payload[1] & 0x0F),
        Direction(payload[1] >> 4 & 0x03),
        (det[0], det[1], det[2], det[3]),
        (det[4], det[5], det[6]),
        det[7],
    )


@dataclass(frozen=True)
class StatusReply:
    """STATUS: busy, the last command id seen, moves since boot."""

    busy: bool
    last_command_id: int
    moves: int


def encode_status_reply(reply: StatusReply) -> bytes:
    """STATUS reply payload (4 bytes)."""
    return bytes(
        [int(reply.busy), reply.last_command_id & 0xFF, reply.moves >> 8 & 0xFF, reply.moves & 0xFF]
    )


def decode_status_reply(payload: bytes) -> StatusReply:
    """Inverse of `encode_status_reply`."""
    _need(payload, 4, "STATUS reply", exact=True)
    return StatusReply(bool(payload[0]), payload[1], payload[2] << 8 | payload[3])


def _need(payload: bytes, size: int, what: str, exact: bool = False) -> None:
    if len(payload) < size or (exact and len(payload) != size):
        raise ValueError(f"{what} payload has {len(payload)} bytes, expected {size}")
