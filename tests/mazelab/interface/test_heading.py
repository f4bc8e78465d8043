"""The heading the IR readings fit, against the cells the camera has shown around the robot
and the maze's border (a 6x6 maze; the robot on (4, 0), the border to its west), and from a
move the camera saw go astray."""

from __future__ import annotations

from mazelab.directions import Cell, Direction
from mazelab.interface.heading import astray_offset, offsets_that_fit
from mazelab.link.results import Readings

CELL = (4, 0)
AROUND = {(5, 0), (3, 0), (4, 1)}  # south, north and east of it: the robot has stood there


def _inside(cell: Cell) -> bool:
    return 0 <= cell[0] < 6 and 0 <= cell[1] < 6


def _reading(heading: Direction, front: bool, right: bool, back: bool, left: bool) -> Readings:
    def counts(seen: bool) -> int:
        return 200 if seen else 8

    return Readings(
        (counts(front), counts(right), counts(back), counts(left)),
        (front, right, back, left),
        (220, 220, 220),
        (False, False, False),
        False,
        heading,
    )


def test_a_robot_facing_the_border_that_believes_it_faces_south() -> None:
    """The drift run that refused south 20,000 times: it reports S, sees something ahead only,
    and the cell to its south is free. Only facing west, the border ahead, fits: one quarter
    turn clockwise of the heading it reports."""
    reading = _reading(Direction.S, front=True, right=False, back=False, left=False)
    assert offsets_that_fit(reading, CELL, AROUND, _inside) == [1]


def test_a_robot_facing_as_it_believes_fits_that_heading_alone() -> None:
    reading = _reading(Direction.S, front=False, right=True, back=False, left=False)
    assert offsets_that_fit(reading, CELL, AROUND, _inside) == [0]


def test_with_nothing_known_around_it_every_heading_fits() -> None:
    """In the open, with no neighbour seen and no border near, the readings tell nothing."""
    reading = _reading(Direction.N, front=True, right=False, back=False, left=False)
    assert offsets_that_fit(reading, (2, 2), set(), _inside) == [0, 1, 2, 3]


def test_a_border_unseen_fits_no_heading() -> None:
    """Nothing seen anywhere next to the border: a robot turned askew, no quarter turn fits."""
    reading = _reading(Direction.N, front=False, right=False, back=False, left=False)
    assert offsets_that_fit(reading, CELL, AROUND, _inside) == []


def test_a_move_gone_a_quarter_astray_from_a_start_off_centre_along_its_way() -> None:
    """The loop that ran out of corrections on lab-6x6-6: the robot stood 0.23 cells north of
    (4, 5)'s centre, was asked south and arrived west, in (4, 4). It stood in the middle
    between the east and west tapes, so no drift crosses one: its heading was a quarter
    off. Before, any start 0.2 cells off its centre, on either axis, gave no evidence."""
    assert astray_offset((4, 5), int(Direction.S), (4, 4), (0.0, -0.23), 0) == 1


def test_a_move_astray_from_a_start_near_the_tape_it_crossed_is_no_evidence() -> None:
    """The same move from 0.3 cells west of the centre: a drive's drift could cross the west
    tape with the heading right."""
    assert astray_offset((4, 5), int(Direction.S), (4, 4), (-0.3, 0.0), 0) is None


def test_a_move_that_went_as_asked_or_not_to_a_neighbour_shows_nothing() -> None:
    assert astray_offset((4, 5), int(Direction.S), (5, 5), (0.0, 0.0), 2) is None
    assert astray_offset((4, 5), int(Direction.S), (2, 5), (0.0, 0.0), 0) is None


def test_a_move_gone_back_the_way_it_came_is_a_half_turn_on_the_belief() -> None:
    assert astray_offset((4, 4), int(Direction.S), (3, 4), (0.05, 0.1), 3) == 1
