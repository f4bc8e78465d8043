"""The robot's side of the protocol: frames in, commands run on the firmware, replies out.

The same rules as hardware/firmware/maze_robot.c: nothing but HELLO before a HELLO; a
repeated request (same sequence number, type and payload) gets the cached reply and is
never executed twice; a request while a move runs gets BUSY; a reboot forgets everything.
"""

from __future__ import annotations

import logging
from collections.abc import Generator
from dataclasses import dataclass

import numpy as np

from mazelab.directions import Direction
from mazelab.link.frames import (
    PROTOCOL_VERSION,
    SOURCE_HOST,
    SOURCE_ROBOT,
    ErrorCode,
    Frame,
    FrameParser,
    MsgType,
    encode,
    make_flags,
)
from mazelab.link.messages import (
    HelloReply,
    MoveReply,
    StatusReply,
    decode_move_request,
    encode_hello_reply,
    encode_move_reply,
    encode_readings,
    encode_status_reply,
)
from mazelab.link.results import MoveResult
from twin.firmware import FIRMWARE_NAME, SimulatedFirmware

log = logging.getLogger(__name__)


@dataclass
class _Job:
    """A MOVE in progress."""

    seq: int
    key: tuple[int, int, bytes]
    command_id: int
    steps: Generator[None, None, MoveResult]


class FirmwareServer:
    """Speaks the protocol for one SimulatedFirmware; time advances through `tick`."""

    def __init__(
        self, firmware: SimulatedFirmware, rng: np.random.Generator, name: str = FIRMWARE_NAME
    ) -> None:
        self.firmware = firmware
        self.rng = rng
        self.name = name
        self.parser = FrameParser(expect="request")
        self.executed_moves = 0
        self.move_log: list[int] = []
        self._boot()

    def _boot(self) -> None:
        self.boot_id = int(self.rng.integers(0, 0x10000))
        self.greeted = False
        self._cache: tuple[tuple[int, int, bytes], bytes] | None = None
        self._job: _Job | None = None
        self.last_command_id = 0
        self.parser = FrameParser(expect="request")

    def reboot(self) -> None:
        """Power cycle: motors off, new boot id, no cache, no greeting; heading believed N."""
        if self._job is not None:
            self._job.steps.close()
        self.firmware.stop()
        self.firmware.heading = Direction.N
        self._boot()
        log.info("robot rebooted, boot id %04x", self.boot_id)

    @property
    def busy(self) -> bool:
        """Whether a move is running."""
        return self._job is not None

    def receive(self, data: bytes) -> bytes:
        """Feed bytes from the host; returns reply bytes to send back at once."""
        out = bytearray()
        for frame in self.parser.feed(data):
            out += self._handle(frame)
        return bytes(out)

    def flush(self) -> bytes:
        """The line from the host went quiet: repair a burst one byte short, answer it."""
        out = bytearray()
        for frame in self.parser.flush():
            out += self._handle(frame)
        return bytes(out)

    def tick(self) -> bytes:
        """One control period of the running move; returns its reply when it finishes."""
        job = self._job
        if job is None:
            return b""
        try:
            next(job.steps)
            return b""
        except StopIteration as done:
            result: MoveResult = done.value
        self._job = None
        self.executed_moves += 1
        self.move_log.append(job.command_id)
        payload = encode_move_reply(MoveReply.of(job.command_id, result.outcome, result.readings))
        reply = self._reply(job.seq, MsgType.MOVE, payload)
        self._cache = (job.key, reply)
        return reply

    def _reply(self, seq: int, kind: int, payload: bytes = b"") -> bytes:
        return encode(Frame(make_flags(ack=True, source=SOURCE_ROBOT), seq, kind, payload))

    def _handle(self, frame: Frame) -> bytes:
        if frame.is_reply or frame.source != SOURCE_HOST:
            return b""  # our own echo, or noise that happened to be a valid frame
        key = (frame.seq, frame.type, frame.payload)
        if self._job is not None and frame.type == MsgType.STOP and self.greeted:
            self._job.steps.close()  # abandon the move: motors off now
            self._job = None
            self.firmware.stop()
        if self._job is not None:
            return self._reply(frame.seq, MsgType.BUSY, bytes([self._job.seq]))
        if self._cache is not None and self._cache[0] == key:
            return self._cache[1]  # a repeat: the same answer, nothing executed again
        if frame.type != MsgType.HELLO and not self.greeted:
            return self._reply(frame.seq, MsgType.ERROR, bytes([ErrorCode.NEED_HELLO]))
        reply = self._execute(frame)
        if reply:
            self._cache = (key, reply)
        return reply

    def _execute(self, frame: Frame) -> bytes:
        handler = (
            {
                MsgType.HELLO: self._hello,
                MsgType.SENSE: self._sense,
                MsgType.MOVE: self._move,
                MsgType.STOP: self._stop,
                MsgType.STATUS: self._status,
            }.get(MsgType(frame.type))
            if frame.type in MsgType._value2member_map_
            else None
        )
        if handler is None:
            return self._reply(frame.seq, MsgType.ERROR, bytes([ErrorCode.UNKNOWN_TYPE]))
        return handler(frame)

    def _hello(self, frame: Frame) -> bytes:
        if not frame.payload or frame.payload[0] != PROTOCOL_VERSION:
            return self._reply(frame.seq, MsgType.ERROR, bytes([ErrorCode.VERSION_MISMATCH]))
        self.greeted = True
        hello = HelloReply(PROTOCOL_VERSION, self.boot_id, self.name)
        return self._reply(frame.seq, MsgType.HELLO, encode_hello_reply(hello))

    def _sense(self, frame: Frame) -> bytes:
        return self._reply(frame.seq, MsgType.SENSE, encode_readings(self.firmware.sense()))

    def _move(self, frame: Frame) -> bytes:
        try:
            direction, command_id = decode_move_request(frame.payload)
        except ValueError:
            return self._reply(frame.seq, MsgType.ERROR, bytes([ErrorCode.BAD_PAYLOAD]))
        self.last_command_id = command_id
        key = (frame.seq, frame.type, frame.payload)
        self._job = _Job(frame.seq, key, command_id, self.firmware.move_steps(direction))
        return b""

    def _stop(self, frame: Frame) -> bytes:
        self.firmware.stop()
        return self._reply(frame.seq, MsgType.STOP)

    def _status(self, frame: Frame) -> bytes:
        status = StatusReply(self.busy, self.last_command_id, self.executed_moves & 0xFFFF)
        return self._reply(frame.seq, MsgType.STATUS, encode_status_reply(status))
