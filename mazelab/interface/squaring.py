"""A robot that refuses every way sets itself square before a hand is asked for.

A robot whose body scraped a cube stands 20-50° askew, where each of its four headings sees
a cube or the border. The firmware's ALIGN (core version 6 on) turns it a full turn on the
spot, finds the grid's ways from where its front IR's verdict changes, and stops square on
the nearest. Once square, its IR readings are matched against the map (a robot that stood
near 45° off may believe the way beside the one it faces).
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from typing import Any

from mazelab.directions import Cell
from mazelab.errors import ProtocolError
from mazelab.interface.heading import HeadingBelief
from mazelab.interface.records import RecordKind
from mazelab.interface.sight import Sight
from mazelab.interface.state import LoopState
from mazelab.link.client import RobotClient
from mazelab.link.messages import core_version
from mazelab.link.results import AlignOutcome, AlignResult

log = logging.getLogger(__name__)
ALIGN_SINCE_CORE_VERSION = 6
ALIGNS_BEFORE_A_HAND = 1  # ALIGNs since the robot last moved, before a hand is asked for


def knows_align(firmware: str | None) -> bool:
    """Whether the firmware named in a HELLO reply (`mazefw-c8-T`, say) has ALIGN."""
    version = core_version(firmware)
    return version is not None and version >= ALIGN_SINCE_CORE_VERSION


class SelfSquaring:
    """ALIGNs the robot over `client` when it refuses every way (`sight` told it moved), each
    logged with `record` before and after, its time counted by `timed` (a phase's timer:
    `timed(action)`)."""

    def __init__(
        self,
        client: RobotClient,
        sight: Sight,
        record: Callable[[dict[str, Any]], None],
        timed: Callable[[Callable[[], AlignResult]], AlignResult],
    ) -> None:
        self.client = client
        self.sight = sight
        self.record = record
        self.timed = timed

    def square(self, st: LoopState, cell: Cell, heading: HeadingBelief) -> bool:
        """ALIGN the robot on `cell`, unless it has ALIGNed since it last moved or its
        firmware has no ALIGN (then False: a hand is next). Counted in `st.aligns`; a
        squared robot's IR then checks the heading belief against the map (`heading`)."""
        if st.aligns_since_moved >= ALIGNS_BEFORE_A_HAND or not knows_align(self.client.firmware):
            return False
        self.record({"kind": RecordKind.ALIGN, "cell": list(cell)})
        self.sight.moved()
        try:
            result = self.timed(self.client.align)
        except ProtocolError as exc:  # a firmware that claims c6 but answers ERROR
            log.warning("the robot did not ALIGN: %s", exc)
            self.record({"kind": RecordKind.ALIGN_RESULT, "outcome": "ERROR"})
            return False
        st.aligns += 1
        st.aligns_since_moved += 1
        self.record({"kind": RecordKind.ALIGN_RESULT, "outcome": result.outcome.name,
                     "heading": result.readings.heading.name})  # fmt: skip
        log.info("the robot on %s ALIGNed: %s", list(cell), result.outcome.name)
        if result.outcome is AlignOutcome.SQUARED:
            fixed = heading.after_refusal(st, cell, result.readings)
            if fixed is not None:
                self.record(fixed)
        return True
