"""The host's robot client: HELLO, SENSE, MOVE, STOP over any Link, with timeouts and retries.

Stop-and-wait: one request in flight, identified by its sequence number; a retry resends
the same bytes with the RETRY flag, and the robot answers a repeated request from its cache,
so a move is executed once however often it is retried. Replies with another sequence
number are stale and dropped. When the retries run out the client raises `LinkDown` and
refuses further commands.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from mazelab.directions import Direction
from mazelab.errors import LinkDown, ProtocolError
from mazelab.link.frames import (
    MAX_FRAME_BYTES,
    OVERHEAD_BYTES,
    PROTOCOL_VERSION,
    REPLY_PAYLOAD_BYTES,
    ErrorCode,
    Frame,
    MsgType,
    airtime_s,
    encode,
    make_flags,
)
from mazelab.link.messages import (
    HelloReply,
    MoveReply,
    StatusReply,
    align_payload,
    decode_align_reply,
    decode_hello_reply,
    decode_move_reply,
    decode_readings,
    decode_status_reply,
    decode_trim,
    hello_payload,
    move_payload,
    trim_payload,
)
from mazelab.link.parser import FrameParser
from mazelab.link.port import Link, LinkStats
from mazelab.link.replies import NoReply, await_reply
from mazelab.link.results import AlignResult, MoveResult, Readings

log = logging.getLogger(__name__)
DEFAULT_MOTION_LIMIT_S = 6.0
PROCESSING_MARGIN_S = 0.25
REBOOTS_IN_A_ROW = 3  # re-HELLOs for one command before its ERROR stands


@dataclass(frozen=True)
class RetryPolicy:
    """How hard the client tries before it declares the link down.

    `retries` bounds the silent timeouts (a dead line is silent); garbled answers mean the
    line is alive and are retried at once, up to `max_attempts` tries in all.
    """

    retries: int = 8
    max_attempts: int = 40
    motion_limit_s: float = DEFAULT_MOTION_LIMIT_S
    drive_expected_s: float = 2.2
    quarter_turn_expected_s: float = 0.6
    align_expected_s: float = 3.5


class RobotClient:
    """Commands for one robot over one link."""

    def __init__(self, link: Link, policy: RetryPolicy | None = None, first_seq: int = 0) -> None:
        self.link = link
        self.policy = policy or RetryPolicy()
        self.stats = LinkStats()
        self._parser = FrameParser(expect="reply")
        self._seq = first_seq & 0xFF
        self._down: str | None = None
        self.boot_id: int | None = None
        self.firmware: str | None = None
        self.heading: Direction | None = None
        # told the quarter turns (clockwise) by which a reboot turned the firmware's own
        # heading: a rebooted robot believes N wherever it faces, and it faces what it
        # believed before (the host's heading belief takes them on)
        self.on_reboot: Callable[[int], None] | None = None

    # -- commands ------------------------------------------------------------------------
    def hello(self) -> HelloReply:
        """Check the protocol version; remember the robot's boot id (a new one means a reboot)."""
        frame = self._transact(MsgType.HELLO, hello_payload(), reply_bytes=MAX_FRAME_BYTES)
        reply = decode_hello_reply(frame.payload)
        if reply.version != PROTOCOL_VERSION:
            raise ProtocolError(
                f"robot speaks protocol {reply.version}, this host {PROTOCOL_VERSION} "
                f"(firmware {reply.firmware})"
            )
        if self.boot_id is not None and reply.boot_id != self.boot_id:
            self.stats.reboots += 1
            log.warning("robot rebooted (boot id %04x -> %04x)", self.boot_id, reply.boot_id)
            self._rebooted()
        self.boot_id, self.firmware = reply.boot_id, reply.firmware
        return reply

    def _rebooted(self) -> None:
        """The firmware's heading frame turned: it believed `heading`, now believes N."""
        turned = 0 if self.heading is None else int(self.heading)
        self.heading = Direction.N if self.heading is not None else None
        if turned and self.on_reboot is not None:
            self.on_reboot(turned)

    def sense(self) -> Readings:
        """All sensor readings."""
        readings = decode_readings(self._command(MsgType.SENSE, b"").payload)
        self.heading = readings.heading
        return readings

    def move(self, direction: Direction) -> MoveResult:
        """Turn to `direction` and drive one cell; the outcome says how it ended.

        The wait before asking again is what such a move usually takes (turn plus drive);
        a robot still moving answers BUSY and the client waits on, up to the motion limit.
        """
        started = self.link.now_s()
        quarters = 0 if self.heading is None else (int(direction) - int(self.heading)) % 4
        turns = {0: 0, 1: 1, 2: 2, 3: 1}[quarters]
        expected = self.policy.drive_expected_s + turns * self.policy.quarter_turn_expected_s
        frame = self._command(
            MsgType.MOVE, move_payload(direction, self._seq),
            motion_s=min(expected, self.policy.motion_limit_s),
        )  # fmt: skip
        reply: MoveReply = decode_move_reply(frame.payload)
        self.heading = reply.heading
        return MoveResult(reply.outcome, reply.readings(), self.link.now_s() - started)

    def align(self) -> AlignResult:
        """Have the robot turn a full turn on the spot and square itself on the grid's nearest
        way (firmware c6 on; older firmware: ProtocolError). The reply's heading is the
        firmware's belief after the quarter turns it made."""
        started = self.link.now_s()
        frame = self._command(
            MsgType.ALIGN, align_payload(self._seq), motion_s=self.policy.align_expected_s
        )
        outcome, reply = decode_align_reply(frame.payload)
        self.heading = reply.heading
        return AlignResult(outcome, reply.readings(), self.link.now_s() - started)

    def stop(self) -> None:
        """Motors off, abandoning any motion."""
        self._command(MsgType.STOP, b"")

    def status(self) -> StatusReply:
        """Busy flag, last command id and move count."""
        return decode_status_reply(self._command(MsgType.STATUS, b"").payload)

    def set_trim(self, trim_per_mille: int) -> int:
        """Have the firmware drive with this servo trim [per mille; 0 forgets the one it
        learned]; returns the trim it now holds. ProtocolError from firmware before core
        version 5, which knows no TRIM."""
        return decode_trim(self._command(MsgType.TRIM, trim_payload(trim_per_mille)).payload)

    # -- transport -----------------------------------------------------------------------
    def _command(self, kind: MsgType, payload: bytes, motion_s: float = 0.0) -> Frame:
        """A command that needs a greeted robot: re-HELLO and resend it if the robot rebooted
        (up to REBOOTS_IN_A_ROW times)."""
        reply_bytes = OVERHEAD_BYTES + REPLY_PAYLOAD_BYTES[kind]
        frame = self._transact(kind, payload, reply_bytes=reply_bytes, motion_s=motion_s)
        for _ in range(REBOOTS_IN_A_ROW):
            if frame.type != MsgType.ERROR or frame.payload[:1] != bytes([ErrorCode.NEED_HELLO]):
                break
            log.warning("robot asks for HELLO (it rebooted); greeting and resending")
            before, reboots, greeted = self.heading, self.stats.reboots, self.boot_id is not None
            self.hello()
            if greeted and self.stats.reboots == reboots:  # its old boot id drawn again
                self.stats.reboots += 1
                self._rebooted()
            if kind == MsgType.MOVE:  # the same way on the floor, in the rebooted frame
                turned = 0 if before is None else int(before)
                payload = move_payload(Direction((payload[0] - turned) % 4), self._seq)
            frame = self._transact(kind, payload, reply_bytes=reply_bytes, motion_s=motion_s)
        if frame.type == MsgType.ERROR:
            code = frame.payload[0] if frame.payload else 0
            name = ErrorCode(code).name if ErrorCode.known(code) else str(code)
            raise ProtocolError(f"robot answered {kind.name} with ERROR {name}")
        return frame

    def _transact(
        self, kind: MsgType, payload: bytes, reply_bytes: int, motion_s: float = 0.0
    ) -> Frame:
        if self._down is not None:
            raise LinkDown(f"link is down ({self._down}); no further commands")
        seq = self._seq
        self._seq = (self._seq + 1) & 0xFF
        baud = self.link.baud
        request = encode(Frame(make_flags(), seq, int(kind), payload))
        timeout = airtime_s(len(request), baud) + airtime_s(reply_bytes, baud) + PROCESSING_MARGIN_S
        timeout += motion_s
        silent = attempts = 0
        echoes = self.stats.echoes
        while True:
            if attempts:
                self.stats.retries += 1
                log.info("retry %d of %s seq %d", attempts, kind.name, seq)
                self._send(encode(Frame(make_flags(retry=True), seq, int(kind), payload)))
            else:
                self._send(request)
            reply = await_reply(
                self.link, self._parser, self.stats, seq, timeout, self.policy.motion_limit_s
            )
            if isinstance(reply, Frame):
                return reply
            attempts += 1
            if reply is NoReply.SILENT:
                silent += 1
                self.stats.timeouts += 1
            else:
                self.stats.garbled += 1
            if silent > self.policy.retries or attempts >= self.policy.max_attempts:
                break
        self._down = f"no answer to {kind.name} after {attempts} tries ({silent} silent)"
        if self.stats.echoes - echoes >= attempts:  # each try heard back, nothing else
            self._down += (
                "; every try came back as the host's own frame: the port echoes (a loopback "
                "such as loop://, or a radio that hears itself) and no robot answers"
            )
        raise LinkDown(f"robot does not answer: {self._down}")

    def _send(self, data: bytes) -> None:
        self.link.write(data)
        self.stats.frames_sent += 1
        self.stats.bytes_sent += len(data)
        self.stats.airtime_s += airtime_s(len(data), self.link.baud)

    def state_dict(self) -> dict[str, Any]:
        """Sequence number, parser, statistics and what the robot told us (for checkpoints)."""
        return {
            "seq": self._seq,
            "parser": self._parser.state_dict(),
            "stats": self.stats.as_dict(),
            "boot_id": self.boot_id,
            "firmware": self.firmware,
            "heading": None if self.heading is None else int(self.heading),
            "down": self._down,
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Inverse of `state_dict`."""
        self._seq = int(state["seq"])
        self._parser.load_state_dict(state["parser"])
        self.stats = LinkStats(**state["stats"])
        self.boot_id = state["boot_id"]
        self.firmware = state["firmware"]
        self.heading = None if state["heading"] is None else Direction(state["heading"])
        self._down = state["down"]

    @property
    def is_down(self) -> bool:
        """Whether retries ran out."""
        return self._down is not None
