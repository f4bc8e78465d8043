"""Replies the camera contradicts: a MOVED into a cube the robot never made counts for the
learner as the bump it was; a refusal toward a cell the camera has seen the robot in is a
fault of the robot's, not an obstacle, is not remembered as one, and its IR readings show a
heading belief a quarter turn off; a robot that refuses every such move gets a hand, and
then stops the run; a walk back whose every move times out stops; a robot off its cell's
centre recentres through a way its IR sees free, never at a cube; a back-out refused, or
leaving the robot as far past, twice gives way to the move itself."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from learners import EnvironmentalInformation
from mazelab.directions import Cell, Direction
from mazelab.interface.correction import CorrectionError
from mazelab.link.results import MoveOutcome, MoveResult
from mazelab.runs.config import RunConfig
from mazelab.runs.opening import open_run
from mazelab.runs.run import Run
from tests.mazelab.runs.stepping import step_toward

START, ABOVE, BESIDE = (5, 0), (4, 0), (5, 1)  # lab-6x6-6: a cube east of BESIDE


def _step_with_a_false_reply(
    run: Run, cell: Cell, move: Direction, outcome: MoveOutcome, patch: pytest.MonkeyPatch
) -> tuple[Any, ...]:
    """One loop step from `cell` whose learner picks `move` and whose robot answers `outcome`
    without moving; the learner's update arguments."""
    loop, client = run.loop, run.client
    loop.corrector.bring_to(cell)
    loop.state.cell, loop.fresh_readings = cell, None
    real_move = client.move

    def lies(command: Direction) -> MoveResult:
        patch.setattr(client, "move", real_move)  # once
        return MoveResult(outcome, client.sense(), 1.0)

    patch.setattr(client, "move", lies)
    update = step_toward(run, move, patch)
    assert run.backend.twin.world.true_cell() == cell, "the robot should not have moved"
    assert loop.state.cell == cell, "the learner's cell should stay where the robot is"
    return update


def _turn_a_quarter_off(run: Run, cell: Cell) -> None:
    """Bring the robot to `cell`, then turn it a quarter clockwise of what its firmware
    believes, at rest, unseen by any move."""
    twin = run.backend.twin
    run.loop.corrector.bring_to(cell)
    twin.world.place_robot(cell, twin.firmware.heading.turned(1))
    for _ in range(30):
        twin.world.step()
    run.loop.corrector.sight.moved()


def _open(tmp_path: Path, max_corrections: int = 1) -> Run:
    config = RunConfig(
        maze="lab-6x6-6", learner="env-dyna", trials=1, seed=0, fsync=False,
        interventions=3, max_corrections=max_corrections,
    )  # fmt: skip
    return open_run(config, tmp_path / "run")


@pytest.mark.slow
def test_a_claimed_move_into_a_cube_is_not_taken_and_the_learner_sees_a_bump(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """MOVED east into the cube (as a drifting robot that counted the wrong tape answers):
    the camera never sees it there and no correction gets it there. Before, the learner saw
    a move to its own cell, and at a border chose it again and again."""
    run = _open(tmp_path)
    try:
        state, action, _, nxt, _, info = _step_with_a_false_reply(
            run, BESIDE, Direction.E, MoveOutcome.MOVED, monkeypatch
        )
        assert (action, nxt) == (int(Direction.E), state), "a step into the cube: not taken"
        assert info["bumped"], "the learner should see the move not taken as a bump"
        assert isinstance(run.learner, EnvironmentalInformation)
        assert int(Direction.E) in run.learner.known_blocked.get(state, set()), (
            "the learner should remember the bump (and pay its penalty)"
        )
        assert int(Direction.E) in run.loop.state.known_blocked.get(BESIDE, set()), (
            "the loop should know east of (5, 1) is blocked"
        )
    finally:
        run.close()


@pytest.mark.slow
def test_a_refusal_toward_a_cell_seen_free_is_no_obstacle(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """BLOCKED north from the start toward a cell the camera has seen the robot in (as a
    robot whose heading belief is off answers): counted, but neither the loop nor the
    learner remembers that way as blocked. Before, such memories walled a drifting robot in
    by the start for thousands of steps."""
    run = _open(tmp_path)
    try:
        run.loop.corrector.bring_to(ABOVE)  # seen there: known free
        assert ABOVE in run.loop.state.known_free
        state, action, _, nxt, _, info = _step_with_a_false_reply(
            run, START, Direction.N, MoveOutcome.BLOCKED, monkeypatch
        )
        assert (action, nxt) == (int(Direction.N), state)
        assert not info["bumped"], "the learner should see a stay, not a bump"
        assert isinstance(run.learner, EnvironmentalInformation)
        assert int(Direction.N) not in run.learner.known_blocked.get(state, set()), (
            "the learner should not remember north of the start as blocked"
        )
        assert int(Direction.N) not in run.loop.state.known_blocked.get(START, set()), (
            "the loop should not remember north of the start as blocked"
        )
        assert run.loop.state.bumps == 1, "the refusal should still be counted"
        assert run.loop.state.blocked == 1, "as a refusal by the IR"
    finally:
        run.close()


@pytest.mark.slow
def test_a_heading_a_quarter_turn_off_is_found_from_the_ir_and_the_map(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The robot on (4, 0) faces a quarter turn clockwise of what its firmware believes (as a
    drifting robot's timed turns leave it), and no move has shown it yet. Asked south, toward
    the start it has been seen on, it faces the border to the west and refuses. Its IR fits
    one heading alone: the loop takes it, and the next move south gets there."""
    run = _open(tmp_path)
    try:
        loop, twin = run.loop, run.backend.twin
        _turn_a_quarter_off(run, ABOVE)
        loop.state.cell, loop.fresh_readings = ABOVE, None
        monkeypatch.setattr(run.learner, "act", lambda *_: int(Direction.S))
        loop.step()
        assert loop.state.cell == ABOVE, "the move south should have been refused"
        assert loop.state.heading_offset == 1, (
            f"the IR should show the heading a quarter turn off, not {loop.state.heading_offset}"
        )
        assert int(Direction.S) not in loop.state.known_blocked.get(ABOVE, set())
        loop.step()
        assert twin.world.true_cell() == START, "with the heading known the move south goes"
        assert loop.state.cell == START
    finally:
        run.close()


@pytest.mark.slow
def test_a_correction_refused_toward_a_cell_seen_free_finds_the_heading_too(
    tmp_path: Path,
) -> None:
    """The same robot turned a quarter off on (4, 0), to be brought back to the start: the
    first correction south is refused, its IR shows the heading, and the second goes."""
    run = _open(tmp_path, max_corrections=12)
    try:
        corrector, twin = run.loop.corrector, run.backend.twin
        _turn_a_quarter_off(run, ABOVE)
        made = corrector.bring_to(START, recentre=False)
        assert twin.world.true_cell() == START
        assert corrector.state.heading_offset == 1, "the IR should have shown the heading"
        assert made == 2, f"one refused correction and one that goes, not {made}"
    finally:
        run.close()


def _on_above_answering(run: Run, outcome: MoveOutcome, patch: pytest.MonkeyPatch) -> None:
    """The robot brought to (4, 0), the loop's cell; from now on every MOVE answers
    `outcome`, the robot standing where it is."""
    client = run.client
    run.loop.corrector.bring_to(ABOVE)
    run.loop.state.cell = ABOVE
    patch.setattr(client, "move", lambda _: MoveResult(outcome, client.sense(), 1.0))


@pytest.mark.slow
def test_a_walk_back_that_never_gets_there_stops_in_one_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Every move of the walk back to the start times out where it stands: after four moves
    a cell of the maze it stops, where it used to end silently away from the start and begin
    the next trial there."""
    run = _open(tmp_path, max_corrections=12)
    try:
        loop = run.loop
        _on_above_answering(run, MoveOutcome.TIMEOUT, monkeypatch)
        with pytest.raises(CorrectionError, match=r"not brought back from \[4, 0\] .* 144 moves"):
            loop.return_to_start()
        assert loop.state.return_moves == 144, "one move a try, four a cell of the 6x6 maze"
    finally:
        run.close()


@pytest.mark.slow
def test_a_back_out_that_leaves_the_robot_as_far_past_gives_way_to_the_move_itself(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The robot stands 0.2 cells east of (4, 4)'s centre, facing a quarter turn clockwise of
    what its firmware believes, to be brought east to (4, 5). Past the tape's reach, it backs
    out west and in again, but the two drives go north and south: it comes back as far east
    as it was, and no look shows a move astray. After two such back-outs the correction
    drives east itself, and gets there. Before, it backed out west again and again, until its
    corrections ran out (the fault sweep's `lab-6x6-6`, `q`, missed lines, seed 0)."""
    run = _open(tmp_path, max_corrections=12)
    try:
        corrector, twin = run.loop.corrector, run.backend.twin
        corrector.state.known_free.update({(3, 4), (4, 3), (4, 4), (4, 5), (5, 4)})
        twin.world.place_robot((4, 4), twin.firmware.heading.turned(1), offset_m=(0.03, 0.0))
        for _ in range(30):
            twin.world.step()
        corrector.sight.moved()
        assert corrector.look() == (4, 4)
        assert corrector.sight.offset_toward(Direction.E) > 0.15, "past the tape's reach"
        records = _records(run, monkeypatch)
        corrector.bring_to((4, 5), recentre=False)
        drives = [r["move"] for r in records if r["kind"] == "recentre"]
        assert drives == ["W", "E", "W", "E"], f"two back-outs west, then no more: {drives}"
        assert not [r for r in records if r["kind"] == "intervention"], "no hand needed"
        assert twin.world.true_cell() == (4, 5)
    finally:
        run.close()


def _records(run: Run, patch: pytest.MonkeyPatch) -> list[dict[str, Any]]:
    """The corrector's step-log records from now on (still written to the log)."""
    records: list[dict[str, Any]] = []
    corrector, write = run.loop.corrector, run.loop.corrector.record

    def keep(record: dict[str, Any]) -> None:
        records.append(record)
        write(record)

    patch.setattr(corrector, "record", keep)
    return records


@pytest.mark.slow
def test_a_robot_that_refuses_every_way_it_has_been_gets_a_hand_then_stops(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A robot askew or wedged refuses every move, toward cells it has stood in too. After 8
    such refusals in a row it squares itself (ALIGN, once until it moves again), then a hand
    sets it square on its cell after each 8 more; when no hand is left the run stops in one
    line. Before, the walk back went on refusing for its 144 moves, or a trial for its
    20,000 steps."""
    run = _open(tmp_path, max_corrections=12)
    try:
        loop = run.loop
        _on_above_answering(run, MoveOutcome.BLOCKED, monkeypatch)
        records = _records(run, monkeypatch)
        with pytest.raises(
            CorrectionError,
            match=r"^the robot on \[4, 0\] refused 8 moves in a row toward cells it has stood "
            r"in, and no hand is left: it may stand askew, or be wedged$",
        ):
            loop.return_to_start()
        hands = [r for r in records if r["kind"] == "intervention"]
        assert [(h["cell"], h["reason"]) for h in hands] == [([4, 0], "8 refusals in a row")] * 3, (
            f"three hands on (4, 0), each saying why: {hands}"
        )
        aligns = [r for r in records if r["kind"] == "align_result"]
        assert [a["outcome"] for a in aligns] == ["SQUARED"], f"one ALIGN first: {aligns}"
        kinds = [r["kind"] for r in records if r["kind"] in ("align", "intervention")]
        assert kinds == ["align", "intervention", "intervention", "intervention"], kinds
        assert loop.state.aligns == 1, "the ALIGN is counted"
        refused = [r for r in records if r.get("outcome") == "BLOCKED"]
        assert len(refused) == 5 * 8, (
            f"8 refusals before the ALIGN, each hand and the stop: {len(refused)}"
        )
    finally:
        run.close()


@pytest.mark.slow
def test_a_recentre_refused_on_its_way_out_does_not_drive_back(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The robot stands off its cell's centre and the drive out to recentre it is refused:
    it is still on its cell, so no drive "back" from the neighbour follows. Before, that
    second drive went on from the cell the robot never reached."""
    run = _open(tmp_path)
    try:
        corrector, client, twin = run.loop.corrector, run.client, run.backend.twin
        corrector.bring_to(ABOVE)
        twin.world.place_robot(ABOVE, twin.firmware.heading, offset_m=(0.0, 0.03))  # north
        corrector.sight.moved()
        assert corrector.look() == ABOVE
        monkeypatch.setattr(
            client, "move", lambda _: MoveResult(MoveOutcome.BLOCKED, client.sense(), 1.0)
        )
        records = _records(run, monkeypatch)
        corrector.recentre(ABOVE)
        drives = [(r["cell"], r["move"]) for r in records if r["kind"] == "recentre"]
        assert drives == [([4, 0], "S")], f"one drive out (south, away from the offset): {drives}"
    finally:
        run.close()


def _recentre_east_of_above(run: Run, patch: pytest.MonkeyPatch) -> list[dict[str, Any]]:
    """Bring the robot to (4, 0), set it 0.13 cells east of the centre and recentre it: the
    records of that."""
    corrector, twin = run.loop.corrector, run.backend.twin
    corrector.bring_to(ABOVE)
    assert (4, 1) not in corrector.state.known_free, "east of (4, 0) is not seen yet"
    twin.world.place_robot(ABOVE, twin.firmware.heading, offset_m=(0.02, 0.0))
    corrector.sight.moved()
    assert corrector.look() == ABOVE
    records = _records(run, patch)
    corrector.recentre(ABOVE)
    return records


@pytest.mark.slow
def test_a_robot_off_centre_recentres_through_a_way_its_ir_sees_free(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The robot stands 0.13 cells east of (4, 0)'s centre, and no cell east or west of it
    has been seen: west is the border, east (4, 1) is free. The IR, asked, sees east free,
    so the recentre drives out there and back, and the robot ends near the centre. Before,
    only cells the camera had seen counted, and the robot drove on off centre (into a
    corridor, its body scraped a cube and turned it askew)."""
    run = _open(tmp_path)
    try:
        twin = run.backend.twin
        records = _recentre_east_of_above(run, monkeypatch)
        drives = [(r["cell"], r["move"]) for r in records if r["kind"] == "recentre"]
        assert drives == [([4, 0], "E"), ([4, 1], "W")], f"out east and back: {drives}"
        x_m, _, _ = twin.world.true_pose()
        centre_x_m, _ = run.maze.cell_centre_m(ABOVE)
        assert abs(x_m - centre_x_m) < 0.007, f"{1e3 * (x_m - centre_x_m):.1f} mm off centre"
    finally:
        run.close()


@pytest.mark.slow
def test_a_recentre_reads_each_axis_from_the_latest_look(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The robot stands east of (4, 0)'s centre; its drive out east and back leaves it north
    of the centre instead (as a drive across can). The north-south axis is judged from the
    look after that drive, so the robot then recentres south and back too. Before, both
    axes were judged from the first look, and the robot drove on off centre."""
    run = _open(tmp_path)
    try:
        corrector, twin = run.loop.corrector, run.backend.twin
        corrector.bring_to((4, 1))  # east of (4, 0): seen free
        corrector.bring_to(ABOVE)
        twin.world.place_robot(ABOVE, twin.firmware.heading, offset_m=(0.02, 0.0))
        corrector.sight.moved()
        assert corrector.look() == ABOVE
        realout_and_back = corrector.out_and_back

        def leaves_it_north(cell: Cell, out: Direction) -> bool:
            monkeypatch.setattr(corrector, "out_and_back", realout_and_back)  # once
            twin.world.place_robot(ABOVE, twin.firmware.heading, offset_m=(0.0, 0.02))
            corrector.sight.moved()
            return True

        monkeypatch.setattr(corrector, "out_and_back", leaves_it_north)
        records = _records(run, monkeypatch)
        corrector.recentre(ABOVE)
        needed = [r["offset"] for r in records if r["kind"] == "recentre_needed"]
        assert len(needed) == 2, f"both axes need recentring, one after the other: {needed}"
        assert needed[1] < 0, f"the second offset is north (negative): {needed}"
        drives = [(r["cell"], r["move"]) for r in records if r["kind"] == "recentre"]
        assert drives == [([4, 0], "S"), ([5, 0], "N")], f"out south and back: {drives}"
    finally:
        run.close()


@pytest.mark.slow
def test_no_recentre_drives_at_a_cube_or_the_border(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """On the goal (0, 5) a cube stands west and the border east: a robot off centre to the
    east has no way out on that axis, and none is driven."""
    run = _open(tmp_path)
    try:
        corrector, twin = run.loop.corrector, run.backend.twin
        twin.world.place_robot((0, 5), twin.firmware.heading, offset_m=(0.02, 0.0))
        corrector.sight.moved()
        assert corrector.look() == (0, 5)
        records = _records(run, monkeypatch)
        corrector.recentre((0, 5))
        drives = [(r["cell"], r["move"]) for r in records if r["kind"] == "recentre"]
        assert drives == [], f"no way east or west of the goal is free: {drives}"
    finally:
        run.close()


@pytest.mark.slow
def test_a_back_out_refused_twice_gives_way_to_the_move_itself(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The robot stands 0.2 cells north of (4, 0)'s centre, to be brought north: past the
    tape's reach, it first backs out south, and the robot refuses that. After two refusals
    the correction drives north itself. Before, it backed out south again and again, until
    its corrections ran out."""
    run = _open(tmp_path, max_corrections=12)
    try:
        corrector, client, twin = run.loop.corrector, run.client, run.backend.twin
        corrector.bring_to((3, 0))
        corrector.bring_to(ABOVE)
        twin.world.place_robot(ABOVE, twin.firmware.heading, offset_m=(0.0, 0.03))
        corrector.sight.moved()
        assert corrector.look() == ABOVE
        real_move = client.move

        def refuses_south_from_above(command: Direction) -> MoveResult:
            if command is Direction.S and twin.world.true_cell() == ABOVE:
                return MoveResult(MoveOutcome.BLOCKED, client.sense(), 1.0)
            return real_move(command)

        monkeypatch.setattr(client, "move", refuses_south_from_above)
        records = _records(run, monkeypatch)
        corrector.bring_to((3, 0), recentre=False)
        backs = [r["move"] for r in records if r["kind"] == "recentre"]
        assert backs == ["S", "S"], f"two back-outs south, then no more: {backs}"
        assert not [r for r in records if r["kind"] == "intervention"], "no hand needed"
        assert twin.world.true_cell() == (3, 0)
    finally:
        run.close()
