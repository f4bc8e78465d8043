"""Recover a frame that lost exactly one byte on the line (a dropped UART byte).

The receiver sees a burst one byte short of a frame. For every position the missing byte
could have had, the CRC-16 pins its value (the CRC is linear, so the value is solved for,
not searched); the repair is accepted only if exactly one frame results. A frame whose
bytes were changed, not dropped, is never repaired: its CRC simply fails.
"""

from __future__ import annotations

from mazelab.link.crc16 import _TABLE, crc16

PREAMBLE = 0x55
SYNC = 0xA7
_TABLE_INDEX = {value: byte for byte, value in enumerate(_TABLE)}
_HIGH_FROM_LOW = {value & 0xFF: byte for byte, value in enumerate(_TABLE)}


def _retreat_zero_byte(state: int) -> int:
    """Undo one CRC step over a zero byte (the step is a bijection on 16-bit states)."""
    high = _HIGH_FROM_LOW[state & 0xFF]
    low = (state ^ _TABLE[high]) >> 8
    return high << 8 | low


def _solve_byte(body: bytearray, index: int, target_crc: int) -> int | None:
    """The value of body[index] that makes crc16(body) == target_crc, or None."""
    body[index] = 0
    syndrome = crc16(body) ^ target_crc
    state = syndrome
    for _ in range(len(body) - index - 1):
        state = _retreat_zero_byte(state)
    return _TABLE_INDEX.get(state)


def _valid(frame: bytes, min_len: int, max_len: int) -> bool:
    if len(frame) < 6 or frame[0] != PREAMBLE or frame[1] != SYNC:
        return False
    length = frame[2]
    if not min_len <= length <= max_len or len(frame) != length + 5:
        return False
    return crc16(frame[2:-2]) == (frame[-2] << 8 | frame[-1])


def repair_single_erasure(received: bytes, min_len: int, max_len: int) -> bytes | None:
    """The unique frame of which `received` is a copy with one byte dropped, else None."""
    size = len(received) + 1
    body_len = size - 4
    if not min_len + 1 <= body_len <= max_len + 1:
        return None
    found: set[bytes] = set()
    for k in range(size):
        frame = bytearray(received[:k]) + b"\x00" + bytearray(received[k:])
        if k == 0:
            frame[0] = PREAMBLE
        elif k == 1:
            frame[1] = SYNC
        elif k == 2:
            frame[2] = body_len - 1
        elif k < 2 + body_len:
            body = frame[2 : 2 + body_len]
            value = _solve_byte(body, k - 2, frame[-2] << 8 | frame[-1])
            if value is None:
                continue
            frame[k] = value
        else:  # a CRC byte was lost: the body is whole, the surviving CRC byte must agree
            crc = crc16(bytes(frame[2 : 2 + body_len]))
            surviving = received[-1]
            if (k == size - 2 and crc & 0xFF != surviving) or (
                k == size - 1 and crc >> 8 != surviving
            ):
                continue
            frame[-2], frame[-1] = crc >> 8, crc & 0xFF
        candidate = bytes(frame)
        if _valid(candidate, min_len, max_len):
            found.add(candidate)
    return found.pop() if len(found) == 1 else None
