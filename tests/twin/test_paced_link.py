"""`--realtime`: the paced link keeps the twin's virtual clock from running ahead of the wall."""

from __future__ import annotations

import time

from mazelab.directions import Direction
from mazelab.interface.backends import PacedLink
from mazelab.link.client import RobotClient
from mazelab.link.results import MoveOutcome
from mazelab.maze.io import load_maze
from twin.link_factory import twin_robot


def test_a_paced_move_takes_its_simulated_time_on_the_wall_clock() -> None:
    robot = twin_robot(load_maze("lab-6x6-6"))
    speed = 10.0
    try:
        link = PacedLink(robot.link, speed=speed)
        client = RobotClient(link)
        started_wall, started_sim = time.monotonic(), link.now_s()
        client.hello()
        result = client.move(Direction.N)
        wall_s = time.monotonic() - started_wall
        sim_s = link.now_s() - started_sim
    finally:
        robot.close()
    assert result.outcome is MoveOutcome.MOVED
    assert sim_s > 1.0, f"a HELLO and a move at 300 baud take seconds of robot time, got {sim_s}"
    assert wall_s >= sim_s / speed - 0.05, (
        f"{sim_s:.2f} s of robot time went by in {wall_s:.2f} s of wall time at {speed:g}x"
    )
