"""The heading the IR readings fit, against the cells the camera has shown around the robot
and the maze's border (a 6x6 maze; the robot on (4, 0), the border to its west)."""

from __future__ import annotations

from mazelab.directions import Cell, Direction
from mazelab.interface.heading import offsets_that_fit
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
