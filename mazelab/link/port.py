"""The byte link between host and robot: one small interface, many adapters."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Protocol


class Link(Protocol):
    """A byte stream to the robot with its own clock (wall time, or the twin's virtual time)."""

    baud: int

    def write(self, data: bytes) -> None:
        """Send bytes (returns once they are handed to the line)."""

    def read(self, timeout_s: float, size: int = 1) -> bytes:
        """Whatever arrives within `timeout_s` (possibly nothing); returns early once `size`
        bytes have arrived (the rest of a frame whose length is known: one call, not one
        call a byte)."""

    def now_s(self) -> float:
        """The link's clock [s]; timeouts are measured on it."""

    def close(self) -> None:
        """Release the line."""


@dataclass
class LinkStats:
    """What the robot client saw on the link."""

    frames_sent: int = 0
    frames_received: int = 0
    bytes_sent: int = 0
    bytes_received: int = 0
    retries: int = 0
    timeouts: int = 0
    garbled: int = 0
    crc_errors: int = 0
    repaired: int = 0
    stale_replies: int = 0
    echoes: int = 0  # the host's own frames heard back (a radio that hears itself)
    busy_replies: int = 0
    reboots: int = 0
    airtime_s: float = 0.0

    def as_dict(self) -> dict[str, float]:
        """Plain dict for logs and summaries."""
        return asdict(self)
