"""CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no final xor).

`crc16` is the standard library's `binascii.crc_hqx`, which computes this CRC in C; the
byte table below serves the single-erasure repair (`repair`), which runs the CRC backwards.
"""

from __future__ import annotations

import binascii

POLY = 0x1021
INIT = 0xFFFF


def _table() -> list[int]:
    table = []
    for byte in range(256):
        crc = byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ POLY) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
        table.append(crc)
    return table


_TABLE = _table()


def crc16(data: bytes | bytearray, crc: int = INIT) -> int:
    """The CRC of `data`, continuing from `crc`; crc16(b"123456789") == 0x29B1."""
    return binascii.crc_hqx(data, crc)
