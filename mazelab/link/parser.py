"""The frame parser: bytes in chunks of any size in, complete CRC-checked frames out, with a
frame one byte short repaired when its CRC allows one answer and the result is exactly what
the receiver expects (`plausible`)."""

from __future__ import annotations

import dataclasses
from collections import deque
from dataclasses import dataclass
from typing import Any, Literal

from mazelab.link.crc16 import crc16
from mazelab.link.frames import (
    MAX_FRAME_BYTES,
    MAX_LEN,
    MIN_LEN,
    OLDER_REPLY_PAYLOAD_BYTES,
    OVERHEAD_BYTES,
    PREAMBLE,
    PROTOCOL_VERSION,
    REPLY_PAYLOAD_BYTES,
    REQUEST_PAYLOAD_BYTES,
    SOURCE_ROBOT,
    SYNC,
    ErrorCode,
    Frame,
    MsgType,
    make_flags,
)
from mazelab.link.messages import TRIM_LIMIT_PER_MILLE, decode_trim
from mazelab.link.repair import repair_single_erasure
from mazelab.state_keys import by_name


@dataclass
class ParserStats:
    """What the parser accepted, repaired and threw away."""

    frames: int = 0
    repaired: int = 0
    crc_errors: int = 0
    length_errors: int = 0
    discarded_bytes: int = 0


PARSER_STATS = tuple(f.name for f in dataclasses.fields(ParserStats))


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
    def missing(self) -> int:
        """Bytes a frame under way still needs at least: the rest of its header (preamble,
        sync, length), or once its length is read the rest of it; 0 with none under way."""
        held = len(self._buffer)
        return 0 if held == 0 else 3 - held if held < 3 else self._need - held

    @property
    def residue(self) -> int:
        """Bytes seen since the last accepted frame (what `flush` may repair)."""
        return len(self._residue)

    def feed(self, data: bytes | bytearray) -> list[Frame]:
        """Consume `data`; return the frames it completed, in order. A frame's body but for
        its last byte is taken in one slice; the last byte, and bytes scanned again after a
        bad frame, go through the state machine one at a time."""
        frames: list[Frame] = []
        rescan: deque[int] = deque()  # bytes to scan again (already in the residue)
        new = bytes(data)
        i, end = 0, len(new)
        while rescan or i < end:
            if rescan:
                again = self._step(rescan.popleft(), frames)
            else:
                buf = self._buffer
                take = min(self._need - len(buf) - 1, end - i) if len(buf) >= 3 else 0
                take = max(take, 1)
                chunk = new[i : i + take]
                i += take
                self._residue += chunk
                if len(self._residue) > MAX_FRAME_BYTES:
                    del self._residue[: len(self._residue) - MAX_FRAME_BYTES]
                if take > 1 or (len(buf) >= 3 and len(buf) + 1 < self._need):
                    buf += chunk  # body bytes: nothing to check until the frame is whole
                    continue
                again = self._step(chunk[0], frames)
            if again:
                rescan.extendleft(reversed(again))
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
        return {
            "buffer": list(self._buffer),
            "need": self._need,
            "residue": list(self._residue),
            "stats": dataclasses.asdict(self.stats),
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Inverse of `state_dict` (also 0.10.0's, with the statistics as a list)."""
        self._buffer = bytearray(state["buffer"])
        self._need = int(state["need"])
        self._residue = bytearray(state["residue"])
        stats = by_name(state["stats"], PARSER_STATS)
        self.stats = ParserStats(**{name: int(stats[name]) for name in PARSER_STATS})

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
    if REQUEST_PAYLOAD_BYTES.get(frame.type) != len(payload):  # type: ignore[call-overload]
        return False
    if frame.type == MsgType.MOVE:
        return payload[0] <= 3
    if frame.type == MsgType.TRIM:
        return abs(decode_trim(payload)) <= TRIM_LIMIT_PER_MILLE
    return frame.type != MsgType.HELLO or payload[0] == PROTOCOL_VERSION


def _plausible_reply(frame: Frame) -> bool:
    payload = frame.payload
    if frame.flags != make_flags(ack=True, source=SOURCE_ROBOT):
        return False
    kind: Any = frame.type  # a byte off the wire: the tables' keys are MsgType
    older = OLDER_REPLY_PAYLOAD_BYTES.get(kind, ())
    if len(payload) != REPLY_PAYLOAD_BYTES.get(kind) and len(payload) not in older:
        return False
    checks = {
        MsgType.SENSE: lambda: payload[8] <= 3,
        MsgType.MOVE: lambda: payload[1] & 0x0F <= 3 and payload[1] >> 6 == 0,
        MsgType.ALIGN: lambda: payload[1] & 0x0F in (0, 1, 3) and payload[1] >> 6 == 0,
        MsgType.STATUS: lambda: payload[0] <= 1,
        MsgType.ERROR: lambda: ErrorCode.known(payload[0]),
    }
    check = checks.get(MsgType(frame.type))
    return check is None or bool(check())
