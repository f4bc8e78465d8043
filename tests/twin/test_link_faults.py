"""The robot client against the twin's firmware over the simulated link, fault by fault."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest

from mazelab.directions import Direction
from mazelab.errors import LinkDown
from mazelab.interface.timed import TimedLink
from mazelab.link.client import RobotClient
from mazelab.link.frames import Frame, MsgType, airtime_s, encode, make_flags
from mazelab.link.messages import (
    hello_payload,
    move_payload,
)
from mazelab.link.parser import FrameParser
from mazelab.link.results import MoveOutcome
from mazelab.maze.io import load_maze
from twin.link_factory import TwinRobot, twin_robot
from twin.sim_link import LinkFaults, OneShot
from twin.world import TwinConfig


@pytest.fixture
def robot() -> Iterator[TwinRobot]:
    bot = twin_robot(load_maze("lab-6x6-6"), TwinConfig(seed=3, noise_scale=0.0))
    yield bot
    bot.close()


@pytest.fixture
def client(robot: TwinRobot) -> RobotClient:
    c = RobotClient(robot.link)
    c.hello()
    return c


def test_clean_link_moves_and_senses(robot: TwinRobot, client: RobotClient) -> None:
    readings = client.sense()
    assert readings.blocked() == (False, False, True, True)
    result = client.move(Direction.N)
    assert result.outcome is MoveOutcome.MOVED
    assert robot.world.true_cell() == (4, 0)
    assert client.stats.retries == 0
    assert robot.firmware.executed_moves == 1


def test_idle_garbage_makes_no_frame(robot: TwinRobot) -> None:
    rng = np.random.default_rng(0)
    garbage = rng.integers(0, 256, 5000).astype(np.uint8).tobytes()
    assert robot.firmware.receive(garbage) == b""
    assert robot.firmware.flush() == b""
    assert robot.firmware.executed_moves == 0
    assert robot.firmware.parser.stats.frames == 0


def test_single_bit_flip_is_rejected_retried_and_succeeds(
    robot: TwinRobot, client: RobotClient
) -> None:
    robot.link.inject(OneShot("to_robot", flip=(5, 3)))
    assert client.move(Direction.N).outcome is MoveOutcome.MOVED
    assert robot.firmware.parser.stats.crc_errors == 1
    assert client.stats.retries == 1
    assert robot.firmware.executed_moves == 1


def test_dropped_byte_mid_frame_is_repaired(robot: TwinRobot, client: RobotClient) -> None:
    robot.link.inject(OneShot("to_robot", drop_index=6))
    assert client.move(Direction.N).outcome is MoveOutcome.MOVED
    assert robot.firmware.parser.stats.repaired == 1
    assert client.stats.retries == 0
    robot.link.inject(OneShot("to_host", drop_index=7))
    assert client.move(Direction.N).outcome is MoveOutcome.MOVED
    assert client.stats.repaired == 1
    assert robot.firmware.executed_moves == 2


def test_length_out_of_range_is_rejected_before_buffering(robot: TwinRobot) -> None:
    assert robot.firmware.receive(b"\x55\xa7\xff" + bytes(40)) == b""
    assert robot.firmware.parser.stats.length_errors == 1
    assert robot.firmware.parser.buffered == 0


def test_lost_command_is_retried_once_executed(robot: TwinRobot, client: RobotClient) -> None:
    robot.link.inject(OneShot("to_robot", drop=True))
    assert client.move(Direction.N).outcome is MoveOutcome.MOVED
    assert client.stats.timeouts == 1
    assert robot.firmware.executed_moves == 1


def test_lost_reply_gets_the_cached_reply_and_one_move(
    robot: TwinRobot, client: RobotClient
) -> None:
    robot.link.inject(OneShot("to_host", drop=True))
    assert client.move(Direction.N).outcome is MoveOutcome.MOVED
    assert client.stats.retries >= 1
    assert robot.firmware.executed_moves == 1
    assert robot.world.true_cell() == (4, 0), "the robot moved once, not twice"


def test_duplicate_frame_executes_once(robot: TwinRobot, client: RobotClient) -> None:
    robot.link.inject(OneShot("to_robot", duplicate=True))
    assert client.move(Direction.N).outcome is MoveOutcome.MOVED
    assert robot.firmware.executed_moves == 1
    assert client.move(Direction.N).outcome is MoveOutcome.MOVED
    assert robot.firmware.executed_moves == 2
    assert robot.world.true_cell() == (3, 0)


def test_stale_and_late_replies_are_ignored(robot: TwinRobot, client: RobotClient) -> None:
    """A reply delayed past the timeout: the retry's cached copy wins, the late one is stale."""
    robot.link.inject(OneShot("to_host", delay_s=8.0))
    first = client.move(Direction.N)
    assert first.outcome is MoveOutcome.MOVED
    readings = client.sense()
    second = client.move(Direction.N)
    assert second.outcome is MoveOutcome.MOVED
    assert readings.heading is Direction.N
    assert client.stats.stale_replies >= 1
    assert robot.firmware.executed_moves == 2


def test_move_while_busy_gets_busy(robot: TwinRobot, client: RobotClient) -> None:
    link = robot.link
    link.write(encode(Frame(make_flags(), 100, MsgType.MOVE, move_payload(Direction.N, 100))))
    link.read(0.5)  # the move has started
    link.write(encode(Frame(make_flags(), 101, MsgType.MOVE, move_payload(Direction.E, 101))))
    parser = FrameParser(expect="reply")
    frames: list[Frame] = []
    for _ in range(100):
        frames += parser.feed(link.read(0.1))
    kinds = {(f.seq, f.type) for f in frames}
    assert (101, MsgType.BUSY) in kinds, f"no BUSY for the second move: {frames}"
    assert (100, MsgType.MOVE) in kinds
    assert robot.firmware.executed_moves == 1


def test_disconnect_mid_frame_raises_link_down_and_refuses_more(
    robot: TwinRobot, client: RobotClient
) -> None:
    client.move(Direction.N)
    robot.link.inject(OneShot("to_robot", cut_after=4))
    with pytest.raises(LinkDown, match="does not answer"):
        client.move(Direction.N)
    assert client.is_down
    with pytest.raises(LinkDown, match="link is down"):
        client.sense()
    assert robot.firmware.executed_moves == 1, "the cut command never ran"
    assert client.stats.timeouts == client.policy.retries + 1


def test_robot_reboot_is_seen_and_nothing_is_deduplicated_falsely(
    robot: TwinRobot, client: RobotClient
) -> None:
    first_boot = client.boot_id
    client.move(Direction.N)
    robot.firmware.reboot()
    assert client.move(Direction.N).outcome is MoveOutcome.MOVED
    assert client.boot_id != first_boot
    assert client.stats.reboots == 1
    assert robot.firmware.executed_moves == 2


def test_after_a_reboot_a_move_still_goes_its_way_on_the_floor(
    robot: TwinRobot, client: RobotClient
) -> None:
    """A rebooted robot believes N wherever it faces: the MOVE resent after the re-HELLO is
    turned into the new frame, and the host is told by how much that frame turned."""
    turned: list[int] = []
    client.on_reboot = turned.append
    assert client.move(Direction.E).outcome is MoveOutcome.MOVED  # on (5, 1), facing east
    robot.firmware.reboot()  # it now believes it faces north
    result = client.move(Direction.N)  # north on the floor, in the frame before the reboot
    assert turned == [1], f"the firmware's frame turned a quarter clockwise, told {turned}"
    assert result.outcome is MoveOutcome.MOVED, result
    assert robot.world.true_cell() == (4, 1), "the resent move went another way than north"
    assert client.heading is Direction.W, "north on the floor is W in the rebooted frame"


def test_a_robot_that_reboots_now_and_then_still_goes_every_way_asked() -> None:
    """A power glitch before a fifth of the commands (`LinkFaults.reboot`): each reboot
    turns the firmware's frame to its N, which the host takes on from `on_reboot`, so the
    robot goes every way the host means on the floor."""
    maze = load_maze("lab-6x6-6")
    bot = twin_robot(maze, TwinConfig(seed=3, noise_scale=0.0), faults=LinkFaults(reboot=0.2))
    client, offset = RobotClient(bot.link), [0]
    client.on_reboot = lambda turned: offset.__setitem__(0, (offset[0] + turned) % 4)
    try:
        client.hello()
        cell = maze.start
        for way in "NNNNEENEWSSESEENNN":  # over free cells, to the goal
            direction = Direction[way]
            result = client.move(Direction((int(direction) - offset[0]) % 4))
            assert result.outcome is MoveOutcome.MOVED, f"{way} from {cell}: {result}"
            cell = direction.step(cell)
            assert bot.world.true_cell() == cell, f"asked {way}, the robot is off {cell}"
        assert bot.link.counters.reboots >= 3, bot.link.counters
        assert client.stats.reboots >= 3, client.stats
    finally:
        bot.close()


def test_rebooted_robot_executes_a_reused_sequence_number(robot: TwinRobot) -> None:
    server = robot.firmware
    hello = encode(Frame(make_flags(), 5, MsgType.HELLO, hello_payload()))
    move = encode(Frame(make_flags(), 6, MsgType.MOVE, move_payload(Direction.N, 6)))
    server.receive(hello)
    server.receive(move)
    while server.busy:
        server.tick()
    server.reboot()
    assert FrameParser(expect="reply").feed(server.receive(move))[0].type == MsgType.ERROR
    server.receive(hello)
    server.receive(move)
    assert server.busy, "after a reboot the same sequence number is a new command"


@pytest.mark.slow
def test_every_move_executed_exactly_once_in_order_under_10_percent_byte_loss() -> None:
    bot = twin_robot(load_maze("lab-15x15"), TwinConfig(seed=8), faults=LinkFaults(drop_byte=0.10))
    try:
        client = RobotClient(bot.link)
        client.hello()
        rng = np.random.default_rng(8)
        sent = []
        for _ in range(1000):
            sent.append(client._seq)
            client.move(Direction(int(rng.integers(4))))
        assert bot.firmware.move_log == sent, "moves lost, repeated or reordered"
        assert client.stats.retries > 100, "10% loss should have forced retries"
    finally:
        bot.close()


class CountingLink(TimedLink):
    """The twin's link, counting the host's reads."""

    reads = 0

    def read(self, timeout_s: float, size: int = 1) -> bytes:
        self.reads += 1
        return super().read(timeout_s, size)


def test_read_returns_once_size_bytes_arrived(robot: TwinRobot) -> None:
    link = robot.link
    link.write(encode(Frame(make_flags(), 0, int(MsgType.HELLO), hello_payload())))
    first = link.read(5.0)
    assert len(first) == 1, "size 1 returns on the first byte"
    byte_s = airtime_s(1, link.baud)
    started = link.now_s()
    rest = link.read(5.0, 6)
    assert len(rest) == 6, f"got {len(rest)} bytes, asked for 6"
    assert link.now_s() - started == pytest.approx(6 * byte_s, abs=0.5 * byte_s)
    started = link.now_s()
    tail = link.read(0.2, 10_000)  # more than will come: what arrived by the timeout
    assert 0 < len(tail) < 10_000
    assert link.now_s() - started == pytest.approx(0.2, abs=1e-9)


def test_a_clean_reply_is_read_in_three_reads(robot: TwinRobot) -> None:
    counting = CountingLink(robot.link)
    client = RobotClient(counting)
    client.hello()
    before = counting.reads
    client.sense()
    # the first byte, the rest of the header, the rest of the frame
    assert counting.reads - before == 3, f"{counting.reads - before} reads for one SENSE"
    assert client.stats.crc_errors == 0


def test_a_trim_set_over_the_link_drives_the_twin_and_outlives_a_reboot(
    robot: TwinRobot, client: RobotClient
) -> None:
    """TRIM through the C core on the twin: the reply and STATUS hold it, the firmware's
    straight drives use it, and a reboot keeps it as it keeps a learned one; TRIM 0 forgets
    it."""
    assert client.set_trim(-40) == -40
    assert client.status().trim_per_mille == -40 == robot.firmware.trim_per_mille
    assert client.move(Direction.N).outcome is MoveOutcome.MOVED, "a move on the set trim"
    before = robot.firmware.trim_per_mille  # (the straight move's squaring may have moved it)
    assert before != 0
    robot.firmware.reboot()
    client.hello()
    assert client.status().trim_per_mille == before, "the reboot lost the trim set by hand"
    assert client.set_trim(0) == 0
    assert robot.firmware.trim_per_mille == 0


class NoisyLink:
    """The twin's link through a host receiver without squelch: each byte time the robot
    is silent brings the host a noise byte (drawn from `rng`), so no gap of silence ever
    ends a reply."""

    def __init__(self, inner: TimedLink, rng: np.random.Generator) -> None:
        self.inner = inner
        self.baud = inner.baud
        self.rng = rng
        self.noise_bytes = 0

    def write(self, data: bytes) -> None:
        """Send."""
        self.inner.write(data)

    def read(self, timeout_s: float, size: int = 1) -> bytes:
        """What arrives within `timeout_s`, noise filling each silent byte time."""
        byte_s = airtime_s(1, self.baud)
        deadline = self.now_s() + timeout_s
        got = b""
        while len(got) < size and self.now_s() < deadline:
            chunk = self.inner.read(min(byte_s, deadline - self.now_s()), size - len(got))
            if not chunk:
                chunk = bytes([int(self.rng.integers(256))])
                self.noise_bytes += 1
            got += chunk
        return got

    def now_s(self) -> float:
        """The twin's clock."""
        return self.inner.now_s()

    def close(self) -> None:
        """Close the twin's link."""
        self.inner.close()


def test_a_garbled_reply_on_a_noisy_line_is_asked_for_again_at_the_deadline(
    robot: TwinRobot,
) -> None:
    """Noise fills every gap, so no gap of silence ends a reply whose CRC failed (the
    parser looks on for a frame among the noise): the host asks again at the deadline, and
    gets its answer."""
    link = NoisyLink(TimedLink(robot.link), np.random.default_rng(1))
    client = RobotClient(link)
    client.hello()
    started = link.now_s()
    client.sense()
    clean_s = link.now_s() - started
    robot.link.inject(OneShot(way="to_host", flip=(8, 3)))  # a payload bit of the reply
    started = link.now_s()
    assert client.sense().heading is not None, "the SENSE asked again was answered"
    garbled_s = link.now_s() - started
    assert (client.stats.crc_errors, client.stats.garbled, client.stats.retries) == (1, 1, 1)
    assert link.noise_bytes > 0, "the line was noisy"
    assert garbled_s > 2 * clean_s, "the retry waited for the deadline"
