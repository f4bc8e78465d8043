"""ALIGN on the twin: a robot standing askew turns a full turn on the spot, reading its
front IR, and stops square on the grid; in a run, a robot that refuses every way squares
itself and goes on, where before it needed a hand.

The oracle is the physics: the robot's true yaw against the grid's ways, and the cell the
camera-free truth of the twin puts it in.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from mazelab.directions import Direction
from mazelab.interface import squaring
from mazelab.interface.correction import CorrectionError
from mazelab.link.results import AlignOutcome
from mazelab.maze.io import load_maze
from mazelab.runs.config import RunConfig
from mazelab.runs.opening import open_run
from mazelab.runs.run import Run
from twin.core_firmware import CoreFirmware
from twin.world import TwinConfig, TwinWorld

SQUARE_DEG = 8.0  # how far off a way ALIGN may leave the robot (the squaring on the tape
# of its next MOVE takes out a few degrees)


def _off_a_way_deg(yaw_rad: float) -> float:
    return (math.degrees(yaw_rad) + 45.0) % 90.0 - 45.0


@pytest.mark.parametrize(
    ("cell", "askew_deg"),
    [((2, 5), 41.0), ((2, 5), -30.0), ((3, 1), 25.0), ((3, 3), -44.0), ((4, 1), 35.0),
     ((0, 1), -20.0), ((1, 3), 38.0), ((5, 1), -27.0)],
)  # fmt: skip
def test_an_askew_robot_aligns_square_on_the_grid(cell: tuple[int, int], askew_deg: float) -> None:
    """lab-6x6-12, where the fault sweep's robots stood askew: from 20-44° off, ALIGN ends
    within SQUARE_DEG of a way, and from up to 35° off the firmware believes the way it
    faces."""
    world = TwinWorld(load_maze("lab-6x6-12"), TwinConfig(seed=3))
    firmware = CoreFirmware(world, np.random.default_rng(0))
    try:
        believed = firmware.heading
        world.place_robot(cell, believed, yaw_error_rad=math.radians(askew_deg))
        result = firmware.align()
        assert result.outcome is AlignOutcome.SQUARED, f"{cell} {askew_deg}°: {result}"
        yaw = world.true_pose()[2]
        off = _off_a_way_deg(yaw)
        assert abs(off) <= SQUARE_DEG, f"{cell} {askew_deg}°: ALIGN left it {off:.1f}° off"
        faces = (math.degrees(yaw - firmware.heading.yaw_rad) + 180.0) % 360.0 - 180.0
        if abs(askew_deg) <= 35.0:
            assert abs(faces) <= SQUARE_DEG, (
                f"{cell} {askew_deg}°: the firmware believes {firmware.heading.name}, the robot "
                f"faces {faces:.0f}° from it"
            )
        assert world.true_cell() == cell, "ALIGN turns on the spot"
        assert 4.0 > result.duration_s > 2.9, f"a full turn and back: {result.duration_s:.2f} s"
    finally:
        world.close()


def test_with_nothing_in_reach_align_reports_no_edge_and_ends_where_it_began() -> None:
    """The middle of lab-15x15's open floor: the front IR sees nothing all round."""
    maze = load_maze("lab-15x15")
    world = TwinWorld(maze, TwinConfig(seed=1))
    firmware = CoreFirmware(world, np.random.default_rng(0))
    try:
        open_cell = next(
            c for c in np.ndindex(maze.rows, maze.cols)
            if all(maze.in_bounds(d.step(c)) and maze.is_free(d.step(c)) for d in Direction)
            and all(maze.is_free((c[0] + dr, c[1] + dc)) for dr in (-1, 1) for dc in (-1, 1))
        )  # fmt: skip
        world.place_robot(open_cell, Direction.N, yaw_error_rad=math.radians(30.0))
        before = world.true_pose()[2]
        result = firmware.align()
        assert result.outcome is AlignOutcome.NO_EDGE, result
        turned = (math.degrees(world.true_pose()[2] - before) + 180.0) % 360.0 - 180.0
        assert abs(turned) < 10.0, f"one full turn brings it back: {turned:.1f}° off"
        assert firmware.heading is Direction.N, "no way found: the heading kept"
    finally:
        world.close()


@contextmanager
def _lab_run_without_a_hand(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, max_corrections: int = 12
) -> Iterator[tuple[Run, list[dict[str, Any]]]]:
    """A lab-6x6-6 run on the twin with no hand to lend, and the records its corrector
    writes to the step log, kept for the test too."""
    config = RunConfig(
        maze="lab-6x6-6", learner="env-dyna", trials=1, seed=0, fsync=False, interventions=0,
        max_corrections=max_corrections,
    )  # fmt: skip
    run = open_run(config, tmp_path / "run")
    corrector, records = run.loop.corrector, []
    write = corrector.record

    def keep(record: dict[str, Any]) -> None:
        records.append(record)
        write(record)

    monkeypatch.setattr(corrector, "record", keep)
    try:
        yield run, records
    finally:
        run.close()


def _askew_in_the_corridor(run: Run, monkeypatch: pytest.MonkeyPatch, aligns: bool) -> None:
    """The robot set 45° askew on lab-6x6-6's (2, 5), in the one-cell corridor by the east
    border, the cells north and south of it known free; its firmware taken for one without
    ALIGN unless `aligns`."""
    twin = run.backend.twin
    run.loop.state.known_free |= {(1, 5), (2, 5), (3, 5)}
    twin.world.place_robot((2, 5), twin.firmware.heading, yaw_error_rad=math.radians(45.0))
    run.loop.corrector.sight.moved()
    if not aligns:
        monkeypatch.setattr(squaring, "knows_align", lambda firmware: False)


@pytest.mark.parametrize("firmware_aligns", [True, False])
def test_a_robot_refusing_every_way_squares_itself_and_goes_on_without_a_hand(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, firmware_aligns: bool
) -> None:
    """Set 45° askew in the one-cell corridor by lab-6x6-6's east border, where the fault
    sweep's robots stopped, and with no hand to lend: the corrections toward the cell to
    the north are refused until the robot squares itself, then it drives there. Taken for
    firmware without ALIGN, the same robot stops the run."""
    with _lab_run_without_a_hand(tmp_path, monkeypatch) as (run, records):
        twin, corrector, st = run.backend.twin, run.loop.corrector, run.loop.state
        _askew_in_the_corridor(run, monkeypatch, firmware_aligns)
        if not firmware_aligns:
            with pytest.raises(CorrectionError, match="refused 8 moves in a row"):
                corrector.bring_to((1, 5))
            return
        corrector.bring_to((1, 5))
        assert twin.world.true_cell() == (1, 5), "the robot should be on the cell asked for"
        kinds = [r["kind"] for r in records]
        assert "align" in kinds, f"the robot should have squared itself: {kinds}"
        assert "intervention" not in kinds, "and needed no hand"
        assert st.aligns == 1, st.aligns
        squared = next(r for r in records if r["kind"] == "align_result")
        assert squared["outcome"] == "SQUARED", squared


@pytest.mark.parametrize("firmware_aligns", [True, False])
def test_a_robot_whose_corrections_run_out_squares_itself_for_one_more_round(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, firmware_aligns: bool
) -> None:
    """The same askew robot with only 3 corrections, fewer than the 8 refusals in a row
    that square it: when they run out, it squares itself and gets one more round, and
    drives to the cell asked for. Firmware without ALIGN stops there, as before."""
    with _lab_run_without_a_hand(tmp_path, monkeypatch, max_corrections=3) as (run, _):
        twin, corrector, st = run.backend.twin, run.loop.corrector, run.loop.state
        _askew_in_the_corridor(run, monkeypatch, firmware_aligns)
        if not firmware_aligns:
            with pytest.raises(CorrectionError, match="after 3 corrections"):
                corrector.bring_to((1, 5))
            return
        corrector.bring_to((1, 5))
        assert twin.world.true_cell() == (1, 5), "the robot should be on the cell asked for"
        assert st.aligns == 1, f"one ALIGN, when the corrections ran out: {st.aligns}"


def test_a_wedged_robot_answering_moved_where_it_stands_is_taken_for_refusing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Set in lab-6x6-6's cell (1, 5) 1.2 in west and 1.5 in north of its centre, the robot
    wedges on the corner of the cube at (0, 4) when it drives west: its line sensors are
    over the tape already, it answers MOVED, and stays (the physics says so). Each such
    move, seen by the camera in the cell it left, is taken for a refusal
    (`went_nowhere`), so the robot squares itself after 8, where it used to answer MOVED
    until its corrections ran out."""
    with _lab_run_without_a_hand(tmp_path, monkeypatch) as (run, records):
        twin, corrector, st = run.backend.twin, run.loop.corrector, run.loop.state
        st.known_free |= {(0, 5), (1, 4), (1, 5), (2, 5)}
        offset_m = (-1.2 * 0.0254, 1.5 * 0.0254)
        twin.world.place_robot((1, 5), twin.firmware.heading, offset_m)
        corrector.sight.moved()
        with pytest.raises(CorrectionError, match="cannot be brought to cell \\[1, 4\\]"):
            corrector.bring_to((1, 4))
        assert twin.world.true_cell() == (1, 5), "the physics: the robot never left (1, 5)"
        kinds = [r["kind"] for r in records]
        nowhere = [r for r in records if r["kind"] == "went_nowhere"]
        assert len(nowhere) >= 8, f"MOVED yet seen where it was, each a refusal: {kinds}"
        assert all(r["cell"] == [1, 5] for r in nowhere), nowhere
        assert "align" in kinds, f"8 of them: the robot should square itself: {kinds}"
