"""The firmware core's frame parser seen from Python: its statistics and what it holds."""

from __future__ import annotations

from contextlib import AbstractContextManager
from typing import Protocol

from mazelab.link.parser import ParserStats
from twin.core_library import CoreLibrary


class ActiveCore(Protocol):
    """What owns a copy of the core's state (a CoreFirmware): the core with it loaded."""

    def active(self) -> AbstractContextManager[CoreLibrary]: ...


class CoreParserView:
    """The frame parser inside `firmware`'s core: what the link tests and statistics read."""

    def __init__(self, firmware: ActiveCore) -> None:
        self._firmware = firmware

    @property
    def stats(self) -> ParserStats:
        """Frames accepted, repaired, and thrown away (CRC, length)."""
        with self._firmware.active() as core:
            values = {name: handle.value for name, handle in core.stats.items()}
        return ParserStats(**values)

    @property
    def buffered(self) -> int:
        """Bytes held for an incomplete frame or not scanned yet."""
        with self._firmware.active() as core:
            return int(core.rx_count.value + core.queue_count.value)
