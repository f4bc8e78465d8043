"""The robot command protocol: frames, message types, an incremental parser. Pure, no I/O.
The payloads of the messages are encoded and decoded in `mazelab.link.messages`.
Frame (both directions), see docs/protocol.md:

    0x55 0xA7 | LEN | FLAGS SEQ TYPE PAYLOAD... | CRC_HI CRC_LO

LEN counts FLAGS, SEQ, TYPE and the payload (3..MAX_LEN); the CRC-16/CCITT-FALSE covers
LEN through the payload. FLAGS: bit 0 ACK (a reply), bit 1 RETRY (a resent request),
bits 2-3 SOURCE (0 host, 1 robot).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

from mazelab.link.crc16 import crc16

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


class WireCode(IntEnum):
    """A code sent as a byte (or part of one): what arrives off the wire may be none of them."""

    @classmethod
    def known(cls, value: int) -> bool:
        """Whether `value` is one of the codes."""
        return value in cls._value2member_map_


class MsgType(WireCode):
    """Message types; replies carry the ACK flag and the request's type (or BUSY / ERROR)."""

    HELLO = 0x01
    SENSE = 0x02
    MOVE = 0x03
    STOP = 0x04
    STATUS = 0x05
    TRIM = 0x06  # since core version 5
    ALIGN = 0x07  # since core version 6
    BUSY = 0x0E
    ERROR = 0x0F


class ErrorCode(WireCode):
    """Codes carried by an ERROR reply."""

    UNKNOWN_TYPE = 1
    BAD_PAYLOAD = 2
    VERSION_MISMATCH = 3
    NEED_HELLO = 4


# payload bytes of each type's requests and replies (a HELLO reply's length varies)
REQUEST_PAYLOAD_BYTES = {
    MsgType.SENSE: 0, MsgType.MOVE: 2, MsgType.STOP: 0, MsgType.STATUS: 0, MsgType.HELLO: 1,
    MsgType.TRIM: 1, MsgType.ALIGN: 1,
}  # fmt: skip
REPLY_PAYLOAD_BYTES = {
    MsgType.SENSE: 9, MsgType.MOVE: 3, MsgType.STOP: 0, MsgType.STATUS: 8, MsgType.TRIM: 1,
    MsgType.ALIGN: 3, MsgType.BUSY: 1, MsgType.ERROR: 1,
}  # fmt: skip
# c3-c7: no control periods; before c3: no trim either
OLDER_REPLY_PAYLOAD_BYTES = {MsgType.STATUS: (5, 4)}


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
