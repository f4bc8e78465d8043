"""A robot stopped on a cell border (its axle on the tape, as a missed line can leave it):
the camera will not place it, so the loop drives it off the tape and brings it to its cell."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from mazelab.directions import Direction
from mazelab.runs.config import RunConfig
from mazelab.runs.opening import open_run


@pytest.mark.slow
def test_a_robot_on_the_tape_is_driven_off_it_and_brought_to_its_cell(tmp_path: Path) -> None:
    records: list[dict[str, object]] = []
    config = RunConfig(maze="lab-6x6-6", trials=1, seed=0, fsync=False, interventions=0)
    run = open_run(config, tmp_path / "run")
    try:
        world = run.backend.twin.world
        corrector = run.loop.corrector
        corrector.record = records.append
        corrector.state.known_free |= {(4, 0), (3, 0)}
        # stopped facing north with its disc on the tape between (4, 0) and (3, 0): placed
        # with the axle there, then moved by what the camera sees the disc off the tape
        cell_m, north_m = world.maze.cell_size_m, world.maze.cell_size_m / 2
        for _ in range(2):
            world.place_robot((4, 0), Direction.N, offset_m=(0.0, north_m))
            for _ in range(60):
                world.step()
            corrector.sight.moved()
            assert corrector.look() is None, "on the tape the camera should place it in no cell"
            seen = corrector.sight.refused
            assert seen is not None, "a look was made"
            assert not math.isnan(seen.u), "the disc itself is in view"
            _, y = corrector.sight.calibration.disc_floor_point(seen.u, seen.v)
            north_m -= (4.0 - y) * cell_m  # floor y runs south
        assert abs(y - 4.0) < 0.005, f"the disc should stand on the tape at row 4, not {y:.4f}"
        made = corrector.bring_to((4, 0), recentre=False)  # no hand: it must drive there
        assert world.true_cell() == (4, 0), "brought to its cell"
        assert made >= 1, "by a correction"
        first = next(r for r in records if r["kind"] == "correction")
        assert first == {"kind": "correction", "cell": [3, 0], "move": "S", "target": [4, 0]}, (
            "off the tape into the target's side first"
        )
    finally:
        run.close()
