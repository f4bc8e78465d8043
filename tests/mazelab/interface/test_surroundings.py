"""What a learner is told of a cell: the IR's blocked flags turned onto the compass by the
heading belief and its offset, the ways the run found blocked, and each way's next state."""

from __future__ import annotations

from mazelab.directions import Direction
from mazelab.interface.state import LoopState
from mazelab.interface.surroundings import Surroundings
from mazelab.link.results import Readings
from mazelab.maze.io import load_maze


def readings(front: bool, right: bool, back: bool, left: bool, heading: Direction) -> Readings:
    """IR flags relative to the robot (front, right, back, left) facing `heading`."""
    return Readings(
        (0, 0, 0, 0), (front, right, back, left), (0, 0, 0), (False,) * 3, False, heading
    )


def test_the_ir_is_turned_onto_the_compass_by_the_heading_and_its_offset() -> None:
    maze = load_maze("lab-6x6-6")
    seen = Surroundings(maze)
    facing_east_front_blocked = readings(True, False, False, False, Direction.E)
    state = LoopState(cell=maze.start)
    info = seen.info(maze.start, facing_east_front_blocked, False, state)
    assert info["blocked"] == (False, True, False, False), f"front toward E: {info['blocked']}"
    state.heading_offset = 1  # the robot really faces a quarter turn clockwise of E: S
    info = seen.info(maze.start, facing_east_front_blocked, True, state)
    assert info["blocked"] == (False, False, True, False), f"front toward S: {info['blocked']}"
    assert info["bumped"] is True


def test_ways_found_blocked_add_to_what_the_ir_sees() -> None:
    maze = load_maze("lab-6x6-6")
    state = LoopState(cell=maze.start, known_blocked={maze.start: {int(Direction.W)}})
    info = Surroundings(maze).info(
        maze.start, readings(False, False, False, False, Direction.N), False, state
    )
    assert info["blocked"] == (False, False, False, True), info["blocked"]


def test_next_states_are_the_neighbours_and_the_cell_itself_past_the_border() -> None:
    maze = load_maze("lab-6x6-6")
    corner = (0, 0)
    info = Surroundings(maze).info(
        corner, readings(False, False, False, False, Direction.N), False, LoopState(cell=corner)
    )
    here = maze.state(corner)
    expected = (here, maze.state((0, 1)), maze.state((1, 0)), here)  # N E S W
    assert info["next_states"] == expected, f"{info['next_states']} != {expected}"
