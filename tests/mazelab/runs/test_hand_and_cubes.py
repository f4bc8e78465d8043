"""The twin's lab hand never puts the robot on a cube: a claimed move into a cube whose
corrections run out lends no hand."""

from __future__ import annotations

from pathlib import Path

import pytest

from mazelab.interface.correction import CorrectionError
from mazelab.runs.config import RunConfig
from mazelab.runs.opening import open_run

CUBE, BESIDE = (5, 2), (5, 1)  # lab-6x6-6: a cube east of the start's neighbour


@pytest.mark.slow
def test_no_hand_puts_the_robot_on_a_cube(tmp_path: Path) -> None:
    config = RunConfig(
        maze="lab-6x6-6", trials=1, seed=0, fsync=False, interventions=3, max_corrections=1
    )  # one correction: it reaches (5, 1), the cube's neighbour, and runs out there
    run = open_run(config, tmp_path / "run")
    try:
        world = run.backend.twin.world
        assert not world.maze.is_free(CUBE), "the test needs a cube there"
        corrector = run.loop.corrector
        with pytest.raises(CorrectionError, match=r"cannot be brought to cell \[5, 2\]"):
            corrector.bring_to(CUBE)
        assert corrector.state.interventions == 0, "a hand was lent toward a cube"
        assert world.true_cell() != CUBE, "the robot stands in the cube's cell"
        corrector.bring_to(BESIDE)  # a free cell: the hand may place it there
        assert world.true_cell() == BESIDE
    finally:
        run.close()
