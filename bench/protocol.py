"""Link figures: bytes and airtime per exchange at 300 baud, and moves per minute of link time
under byte loss. Run: python -m bench.protocol [--quick]"""

from __future__ import annotations

import argparse

import numpy as np

from bench.common import machine
from mazelab.directions import Direction
from mazelab.link.client import RobotClient
from mazelab.link.frames import (
    Frame,
    MsgType,
    airtime_s,
    encode,
    make_flags,
)
from mazelab.link.messages import (
    MoveReply,
    encode_move_reply,
    encode_readings,
    hello_payload,
    move_payload,
)
from mazelab.link.results import MoveOutcome
from mazelab.maze.io import load_maze
from twin.link_factory import twin_robot
from twin.sim_link import LinkFaults
from twin.world import TwinConfig

BAUD = 300


def exchange_sizes() -> None:
    """Bytes on the air for each request/reply pair."""
    sense = len(encode(Frame(make_flags(), 0, MsgType.SENSE, b"")))
    robot = TwinConfig()
    del robot
    from mazelab.link.results import Readings

    readings = Readings((0, 0, 0, 0), (False,) * 4, (0, 0, 0), (False,) * 3, False, Direction.N)
    sense_reply = len(
        encode(Frame(make_flags(ack=True), 0, MsgType.SENSE, encode_readings(readings)))
    )
    move = len(encode(Frame(make_flags(), 0, MsgType.MOVE, move_payload(Direction.N, 0))))
    move_reply = len(
        encode(
            Frame(
                make_flags(ack=True),
                0,
                MsgType.MOVE,
                encode_move_reply(MoveReply.of(0, MoveOutcome.MOVED, readings)),
            )
        )
    )
    hello = len(encode(Frame(make_flags(), 0, MsgType.HELLO, hello_payload())))
    for name, request, reply in (
        ("hello", hello, 8 + 3 + 12),
        ("sense", sense, sense_reply),
        ("move", move, move_reply),
    ):
        total = request + reply
        print(
            f"{name:6s} request {request:2d} B + reply {reply:2d} B = {total:2d} B, "
            f"airtime {airtime_s(total, BAUD):.3f} s at {BAUD} baud (10 bits a byte)"
        )
    print("target: a move exchange <= 28 bytes")


def moves_per_minute(loss: float, moves: int, seed: int) -> tuple[float, float, dict[str, int]]:
    """(moves per minute of link time, link seconds per move, client counters) at `loss`."""
    robot = twin_robot(
        load_maze("lab-15x15"), TwinConfig(seed=seed), baud=BAUD, faults=LinkFaults(drop_byte=loss)
    )
    client = RobotClient(robot.link)
    client.hello()
    rng = np.random.default_rng(seed)
    start = robot.link.now_s()
    for _ in range(moves):
        client.move(Direction(int(rng.integers(4))))
    elapsed = robot.link.now_s() - start
    executed = robot.firmware.executed_moves
    robot.close()
    assert executed == moves, f"{executed} moves executed for {moves} commands"
    stats = client.stats
    counters = {
        "retries": stats.retries,
        "timeouts": stats.timeouts,
        "garbled": stats.garbled,
        "repaired": stats.repaired,
    }
    return 60 * moves / elapsed, elapsed / moves, counters


def main() -> None:
    """Print the figures; the loss-free rate is the baseline measured in this process."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    moves = 60 if args.quick else 300
    print(f"machine: {machine()}")
    exchange_sizes()
    base = None
    for loss in (0.0, 0.01, 0.05, 0.10):
        rate, per_move, counters = moves_per_minute(loss, moves, seed=1)
        base = base or rate
        print(
            f"byte loss {loss:4.0%}: {rate:5.1f} moves per minute of link time "
            f"({per_move:.2f} s a move, motion included), x{rate / base:.2f} of loss-free; "
            f"{counters}"
        )
    print("target: >= 0.80 of the loss-free rate at 5% loss")


if __name__ == "__main__":
    main()
