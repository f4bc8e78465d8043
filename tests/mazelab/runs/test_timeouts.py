"""A MOVE that times out: taken as made when the camera sees the robot in the cell it was
sent to (its line sensors missed the tape, and the to-line limit stopped it a little past
it), the robot then recentred there, in a learning step, a recentre and the walk back; a
stay, as before, when the camera sees it where it was. On the twin's physics, camera and
firmware core, lab-6x6-6."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from mazelab.directions import Direction
from mazelab.interface.recentring import RECENTRE_CELLS
from mazelab.interface.return_walk import walk_to_start
from mazelab.interface.state import LoopState
from mazelab.link.results import MoveOutcome, MoveResult
from mazelab.runs.config import RunConfig
from mazelab.runs.opening import open_run
from mazelab.runs.run import Run
from tests.mazelab.runs.stepping import step_toward

START, ABOVE = (5, 0), (4, 0)  # lab-6x6-6's start, and the free cell north of it


@pytest.fixture
def run(tmp_path: Path) -> Iterator[Run]:
    config = RunConfig(maze="lab-6x6-6", learner="env-dyna", trials=1, seed=0, fsync=False)
    opened = open_run(config, tmp_path / "run")
    yield opened
    opened.close()


@pytest.mark.slow
def test_a_move_whose_tape_went_unseen_times_out_in_its_cell_and_is_taken(
    run: Run, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Every crossing unseen for one MOVE north: the firmware core drives on to its to-line
    limit and answers TIMEOUT with the robot in the cell north. Before 0.21.0 the learner saw
    a stay, and the next step's correction drove the robot back to the start."""
    twin, st = run.backend.twin, run.loop.state
    assert twin is not None
    assert st.cell == START
    twin.world.line.miss_rate = 1.0
    state, action, _, nxt, _, info = step_toward(run, Direction.N, monkeypatch)
    twin.world.line.miss_rate = 0.0
    assert twin.firmware.move_log, "the MOVE should have run on the firmware core"
    assert st.timeouts == 1, "the unseen tape should end the drive at the to-line limit"
    assert twin.world.true_cell() == ABOVE, "the drive should stop past the tape, in the cell"
    assert (action, st.cell) == (int(Direction.N), ABOVE), "the move should be taken as made"
    assert nxt == run.maze.state(ABOVE) != state, "the learner should see the move made"
    assert not info["bumped"]
    assert st.timeouts_arrived == 1
    short = -run.loop.corrector.sight.offset_toward(Direction.N)
    assert short > RECENTRE_CELLS, f"the drive should stop short of the centre (by {short})"
    moves, recentres = len(twin.firmware.move_log), st.recentres
    run.loop.corrector.bring_to(ABOVE)  # what the next step's look does
    assert twin.world.true_cell() == ABOVE
    assert run.loop.corrector.sight.near_centre(RECENTRE_CELLS), "it should be recentred"
    assert len(twin.firmware.move_log) - moves == 2, "out to the start and back should do it"
    assert st.recentres == recentres + 1, "as one recentre"
    assert st.corrections == 0, (
        "the way out to the start times out there too (the line sensors stand past the tape): "
        "the robot went, and drives back as the recentre's, not as a correction"
    )


@pytest.mark.slow
def test_a_walk_back_whose_move_times_out_in_the_next_cell_goes_on_from_there(
    run: Run, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The walk back to the start, from the cell north of it, its one move's tape unseen."""
    twin, st, corrector = run.backend.twin, run.loop.state, run.loop.corrector
    assert twin is not None
    corrector.bring_to(ABOVE)  # (a correction)
    st.cell, corrections = ABOVE, st.corrections
    real_move = run.client.move

    def blind_once(command: Direction) -> MoveResult:
        monkeypatch.setattr(run.client, "move", real_move)
        twin.world.line.miss_rate = 1.0
        try:
            return real_move(command)
        finally:
            twin.world.line.miss_rate = 0.0

    monkeypatch.setattr(run.client, "move", blind_once)
    records: list[dict[str, Any]] = []
    corrector.record = records.append
    walk_to_start(corrector, run.maze)
    outcomes = [r["outcome"] for r in records if r["kind"] == "return_result"]
    assert outcomes == ["TIMEOUT"], f"one move back, timed out in the start: {outcomes}"
    assert (st.cell, twin.world.true_cell()) == (START, START)
    assert st.corrections == corrections, "the robot got there: nothing to correct"
    assert corrector.sight.near_centre(RECENTRE_CELLS), "and it is recentred there"


@pytest.mark.slow
def test_a_time_out_where_the_robot_stood_is_a_stay(
    run: Run, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A TIMEOUT with the robot still on the start (a stuck robot's): the learner sees a stay,
    and nothing counts it as arrived."""
    client, st = run.client, run.loop.state
    real_move = client.move

    def stuck(command: Direction) -> MoveResult:
        monkeypatch.setattr(client, "move", real_move)  # once
        return MoveResult(MoveOutcome.TIMEOUT, client.sense(), 5.0)

    monkeypatch.setattr(client, "move", stuck)
    state, _, _, nxt, _, info = step_toward(run, Direction.N, monkeypatch)
    assert st.cell == START, "a robot the camera sees where it was stays"
    assert nxt == state, "the learner should see a stay"
    assert not info["bumped"], "a time-out is no bump"
    assert (st.timeouts, st.timeouts_arrived) == (1, 0)


def test_a_checkpoint_keeps_the_arrived_time_outs_and_an_older_one_has_none() -> None:
    state = LoopState(cell=START, timeouts=3, timeouts_arrived=2)
    saved = state.state_dict()
    assert LoopState.from_dict(saved).timeouts_arrived == 2
    del saved["counters"]["timeouts_arrived"]  # as 0.20.0 wrote it
    assert LoopState.from_dict(saved).timeouts_arrived == 0
