"""The first step's readings: kept from the start only while nothing moved the robot."""

from __future__ import annotations

from pathlib import Path

import pytest

from mazelab.runs.config import RunConfig
from mazelab.runs.opening import open_run


@pytest.mark.slow
def test_a_hand_at_the_start_makes_the_first_step_ask_again(tmp_path: Path) -> None:
    config = RunConfig(
        maze="lab-6x6-6", trials=1, seed=0, fsync=False, interventions=1, max_corrections=2
    )
    run = open_run(config, tmp_path / "run")
    try:
        loop = run.loop
        assert loop is not None, "started"
        assert loop.fresh_readings is not None, "on its cell at the start: no second SENSE"
        world = run.backend.twin.world
        world.robot.place(3.0, 3.0, 0.0)  # lifted out of the camera's view
        for _ in range(20):
            world.step()
        loop.corrector.sight.moved()
        sent = loop.client.stats.frames_sent
        loop.initialise()
        assert loop.state.interventions == 1, "the camera never saw it: a hand placed it"
        assert world.true_cell() == world.maze.start, "placed on the start cell"
        assert loop.client.stats.frames_sent - sent == 2, "greeted and sensed, nothing else"
        assert loop.fresh_readings is None, (
            "the readings were taken before the hand moved the robot: the first step must ask again"
        )
    finally:
        run.close()
