"""Waiting on a link for the robot's reply to one request: what the host reads, when it
stops reading, and what it counts on the way (`LinkStats`)."""

from __future__ import annotations

import enum
import functools
from collections.abc import Callable

from mazelab.link.frames import (
    MAX_FRAME_BYTES,
    SOURCE_HOST,
    SOURCE_ROBOT,
    Frame,
    MsgType,
    airtime_s,
)
from mazelab.link.parser import FrameParser
from mazelab.link.port import Link, LinkStats

GAP_BYTES = 3  # a quiet line this many byte times long ends the answer


class NoReply(enum.Enum):
    """Why no reply came: nothing by the deadline, or an answer that could not be read."""

    SILENT = "silent"
    GARBLED = "garbled"


def await_reply(
    link: Link,
    parser: FrameParser,
    stats: LinkStats,
    seq: int,
    timeout_s: float,
    motion_limit_s: float,
) -> Frame | NoReply:
    """The reply to request `seq` read from `link` through `parser`, within `timeout_s`
    (a BUSY reply extends the wait by `motion_limit_s`); `NoReply` when none came.

    Once an answer starts, the line is read a gap at a time: a gap of silence after bytes
    that make no frame ends the answer (repair is tried, then a fast retry). An answer
    still arriving at the deadline gets the time of one more frame.
    """
    baud = link.baud
    gap = GAP_BYTES * airtime_s(1, baud)
    deadline = link.now_s() + timeout_s
    extended = False
    while True:
        remaining = deadline - link.now_s()
        if remaining <= 0:
            if parser.residue and not extended:
                deadline = link.now_s() + airtime_s(MAX_FRAME_BYTES, baud) + gap
                extended = True
                continue
            return NoReply.GARBLED if parser.residue else NoReply.SILENT
        # nothing held yet: wait for the first byte in one read (it returns on data);
        # an answer under way is read a gap at a time, so that its end is noticed — the
        # rest of a frame whose length is known in one read, its airtime and a gap long
        want = parser.missing
        if want > 1:
            window = min(remaining, airtime_s(want, baud) + gap)
        else:
            window = min(remaining, gap) if parser.residue else remaining
        data = link.read(window, max(1, want))
        if data:
            stats.bytes_received += len(data)
            stats.airtime_s += airtime_s(len(data), baud)
            frames = _counting_crc(parser, stats, functools.partial(parser.feed, data))
        elif window >= gap and parser.residue:
            frames = _counting_crc(parser, stats, parser.flush)
            if not frames:
                return NoReply.GARBLED  # an answer came but could not be read: ask again now
        else:
            continue
        reply, busy = _answer(frames, seq, stats)
        if busy:  # still executing: wait on, as long as a move may take
            deadline = max(deadline, link.now_s() + motion_limit_s)
        if reply is not None:
            return reply


def _answer(frames: list[Frame], seq: int, stats: LinkStats) -> tuple[Frame | None, bool]:
    """The reply to `seq` among `frames` (None: not there) and whether the robot said BUSY
    before it; the others counted: the host's own frames heard back (an echo), replies to
    earlier requests."""
    busy = False
    for frame in frames:
        stats.frames_received += 1
        if frame.source == SOURCE_HOST and not frame.is_reply:
            stats.echoes += 1
        elif not frame.is_reply or frame.source != SOURCE_ROBOT or frame.seq != seq:
            stats.stale_replies += 1
        elif frame.type == MsgType.BUSY:
            stats.busy_replies += 1
            busy = True
        else:
            return frame, busy
    return None, busy


def _counting_crc(
    parser: FrameParser, stats: LinkStats, parse: Callable[[], list[Frame]]
) -> list[Frame]:
    """`parse()`'s frames, the CRC errors and repairs it met added to `stats`."""
    before = parser.stats.crc_errors, parser.stats.repaired
    frames = parse()
    stats.crc_errors += parser.stats.crc_errors - before[0]
    stats.repaired += parser.stats.repaired - before[1]
    return frames
