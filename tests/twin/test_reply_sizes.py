"""The host's tables of payload sizes are the robot's C core's: each request, at the size
`REQUEST_PAYLOAD_BYTES` gives it, is answered on the twin with a reply of the size
`REPLY_PAYLOAD_BYTES` gives the reply's type. The host times its waits by these sizes and
its parser vets repaired frames against them (until 0.23.0 STATUS's said 4 bytes; the core
has sent 5 since core version 3)."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from mazelab.directions import Direction
from mazelab.link.frames import (
    REPLY_PAYLOAD_BYTES,
    REQUEST_PAYLOAD_BYTES,
    Frame,
    MsgType,
    encode,
    make_flags,
)
from mazelab.link.messages import align_payload, hello_payload, move_payload, trim_payload
from mazelab.link.parser import FrameParser
from mazelab.maze.io import load_maze
from twin.link_factory import TwinRobot, twin_robot
from twin.world import TwinConfig

UNKNOWN_TYPE = 0x3F  # no request has this type: the core answers ERROR


@pytest.fixture(scope="module")
def robot() -> Iterator[TwinRobot]:
    twin = twin_robot(load_maze("lab-6x6-6"), TwinConfig(seed=0))
    try:
        yield twin
    finally:
        twin.world.close()


def _send(robot: TwinRobot, seq: int, kind: int, payload: bytes = b"") -> None:
    robot.link.write(encode(Frame(make_flags(), seq, kind, payload)))


def _reply(robot: TwinRobot, wait_s: float = 3.0) -> Frame:
    """The next frame from the robot, within `wait_s` of its clock (at 300 baud a HELLO
    and its reply take 1 s)."""
    parser = FrameParser()
    deadline = robot.link.now_s() + wait_s
    while robot.link.now_s() < deadline:
        frames = parser.feed(robot.link.read(0.05, 64))
        if frames:
            assert len(frames) == 1, f"one reply expected, got {frames}"
            return frames[0]
    raise AssertionError(f"no reply in {wait_s} s of the robot's clock")


def _check(frame: Frame, kind: MsgType) -> None:
    assert frame.type == kind, f"a {kind.name} reply expected, got type {frame.type:#04x}"
    assert len(frame.payload) == REPLY_PAYLOAD_BYTES[kind], (
        f"the core's {kind.name} reply carries {len(frame.payload)} payload bytes; "
        f"REPLY_PAYLOAD_BYTES says {REPLY_PAYLOAD_BYTES[kind]}"
    )


def test_every_reply_is_the_size_the_hosts_table_gives_it(robot: TwinRobot) -> None:
    requests = {
        MsgType.HELLO: hello_payload(),
        MsgType.SENSE: b"",
        MsgType.STATUS: b"",
        MsgType.TRIM: trim_payload(0),
        MsgType.STOP: b"",
    }
    motions = {MsgType.MOVE, MsgType.ALIGN}
    assert set(requests) | motions == set(REQUEST_PAYLOAD_BYTES), "a request left out"
    seq = 0
    for kind, payload in requests.items():
        assert len(payload) == REQUEST_PAYLOAD_BYTES[kind], f"{kind.name}'s request payload"
        seq += 1
        _send(robot, seq, kind, payload)
        reply = _reply(robot)
        if kind == MsgType.HELLO:  # its length varies with the firmware's name
            assert reply.type == MsgType.HELLO, f"HELLO answered with type {reply.type:#04x}"
            continue
        _check(reply, kind)
    # a MOVE: a SENSE sent while it runs is answered BUSY, then the move's own reply
    maze, heading = robot.world.maze, int(robot.firmware.heading)
    way, _ = maze.free_neighbours(maze.start)[0]
    move = move_payload(Direction((int(way) - heading) % 4), 7)  # in the robot's own frame
    assert len(move) == REQUEST_PAYLOAD_BYTES[MsgType.MOVE], "MOVE's request payload"
    _send(robot, seq + 1, MsgType.MOVE, move)
    _send(robot, seq + 2, MsgType.SENSE)
    _check(_reply(robot), MsgType.BUSY)
    _check(_reply(robot, wait_s=30.0), MsgType.MOVE)
    # an ALIGN likewise (a full turn on the spot: 3.4 s)
    align = align_payload(8)
    assert len(align) == REQUEST_PAYLOAD_BYTES[MsgType.ALIGN], "ALIGN's request payload"
    _send(robot, seq + 3, MsgType.ALIGN, align)
    _send(robot, seq + 4, MsgType.SENSE)
    _check(_reply(robot), MsgType.BUSY)
    _check(_reply(robot, wait_s=30.0), MsgType.ALIGN)
    _send(robot, seq + 5, UNKNOWN_TYPE)
    _check(_reply(robot), MsgType.ERROR)
