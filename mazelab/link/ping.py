"""A link check before a lab run: SENSE exchanges one after another, each timed, with what
the client counted on the way — how good the radio is, in figures a run's time can be judged
by (a 10-trial run on `lab-15x15` makes about 1,700 MOVE exchanges)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from mazelab.errors import LinkDown
from mazelab.link.client import RobotClient
from mazelab.link.frames import (
    OVERHEAD_BYTES,
    REPLY_PAYLOAD_BYTES,
    REQUEST_PAYLOAD_BYTES,
    MsgType,
    airtime_s,
)
from mazelab.link.port import LinkStats

COUNTED = ("retries", "timeouts", "crc_errors", "repaired", "stale_replies", "echoes", "reboots")


def exchange_bytes(kind: MsgType) -> int:
    """The bytes on the air of one clean exchange of `kind`: its request and its reply."""
    return 2 * OVERHEAD_BYTES + REQUEST_PAYLOAD_BYTES[kind] + REPLY_PAYLOAD_BYTES[kind]


@dataclass(frozen=True)
class PingReport:
    """`asked` SENSE exchanges: how long each answered one took [s] on the link's clock
    (retries included), how many needed a retry, what the client counted meanwhile, the
    airtime of one clean exchange at the link's baud [s], and why the link went down (None:
    it did not)."""

    asked: int
    round_trips_s: tuple[float, ...]
    retried: int
    counts: dict[str, int]
    clean_s: float
    down: str | None = None

    @property
    def answered(self) -> int:
        """Exchanges that got their reply."""
        return len(self.round_trips_s)


def ping(client: RobotClient, count: int) -> PingReport:
    """`count` SENSE exchanges through `client` (a greeted one), until the link goes down."""
    before = dataclasses.replace(client.stats)
    trips: list[float] = []
    retried = 0
    down = None
    for _ in range(count):
        retries, started = client.stats.retries, client.link.now_s()
        try:
            client.sense()
        except LinkDown as exc:
            down = str(exc)
            break
        trips.append(client.link.now_s() - started)
        retried += client.stats.retries > retries
    counts = stats_delta(client.stats, before)
    clean = airtime_s(exchange_bytes(MsgType.SENSE), client.link.baud)
    return PingReport(count, tuple(trips), retried, counts, clean, down)


def ping_lines(report: PingReport) -> list[str]:
    """The report in a few lines: answers, round trips against a clean exchange's airtime,
    what the client counted, and why the link went down if it did."""
    lines = [
        f"ping: {report.answered} of {report.asked} SENSE exchanges answered, "
        f"{report.retried} after a retry"
    ]
    if report.round_trips_s:
        trips = np.asarray(report.round_trips_s)
        lines.append(
            f"  round trip {np.median(trips):.2f} s median, {np.percentile(trips, 95):.2f} s at "
            f"the 95th percentile, {trips.max():.2f} s at most (the bytes' airtime alone: "
            f"{report.clean_s:.2f} s)"
        )
    counted = ", ".join(f"{name.replace('_', ' ')} {n}" for name, n in report.counts.items())
    lines.append(f"  counted: {counted}")
    if report.counts["echoes"]:
        lines.append("  the port hears the host's own frames (a radio that hears itself)")
    if report.down is not None:
        lines.append(f"  the link went down: {report.down}")
    return lines


def stats_delta(after: LinkStats, before: LinkStats) -> dict[str, int]:
    """What the client counted between two copies of its statistics."""
    return {name: getattr(after, name) - getattr(before, name) for name in COUNTED}
