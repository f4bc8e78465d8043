"""Routes over the cells the camera has seen: BFS first steps, and what to do off the map."""

from __future__ import annotations

from mazelab.directions import Direction
from mazelab.interface.routes import distance_over, first_step, off_border


def test_first_step_follows_the_shortest_route_over_known_cells() -> None:
    free = {(0, 0), (0, 1), (0, 2), (1, 2), (2, 2)}
    assert first_step((0, 0), (2, 2), free) is Direction.E
    assert first_step((0, 2), (2, 2), free) is Direction.S


def test_off_the_known_cells_it_heads_for_the_target_not_back_and_forth() -> None:
    """After a crash the robot stands where the camera never saw it: (3, 0) is known, the
    target (5, 1) is, the cells between are not. Stepping back to the known (2, 0) would only
    come back: head toward the target instead."""
    free = {(2, 0), (3, 0), (5, 0), (5, 1)}
    assert first_step((3, 0), (5, 1), free) is Direction.S
    assert first_step((3, 0), (5, 1), free, avoid={((3, 0), Direction.S)}) is Direction.E


def test_with_every_move_toward_it_refused_it_takes_a_known_neighbour() -> None:
    avoid = {((3, 0), Direction.S), ((3, 0), Direction.E)}
    assert first_step((3, 0), (5, 1), {(2, 0)}, avoid) is Direction.N


def test_distance_over_known_cells_only() -> None:
    cells = {(0, 0), (0, 1), (1, 1)}
    dist = distance_over(cells, (1, 1), (2, 2))
    assert dist.tolist() == [[2, 1], [-1, 0]]


FREE_3X3 = {(r, c) for r in range(3) for c in range(3)}


def test_off_border_drives_off_a_row_border_toward_the_target() -> None:
    # the axle 0.002 cells south of the tape between rows 0 and 1, in column 2
    assert off_border((2.5, 1.002), target=(0, 2), free=FREE_3X3) == ((1, 2), Direction.N)
    assert off_border((2.5, 1.002), target=(2, 2), free=FREE_3X3) == ((0, 2), Direction.S)


def test_off_border_drives_off_a_column_border_and_only_into_known_cells() -> None:
    # on the tape between columns 0 and 1, in row 1: the target's side (west) first
    assert off_border((0.998, 1.4), target=(1, 0), free=FREE_3X3) == ((1, 1), Direction.W)
    # the west cell never seen free: the other way, off the tape into the east one
    free = FREE_3X3 - {(1, 0)}
    assert off_border((0.998, 1.4), target=(1, 0), free=free) == ((1, 0), Direction.E)
    assert off_border((0.998, 1.4), target=(1, 0), free=free - {(1, 1)}) is None, "nowhere known"


def test_off_border_is_none_off_a_border() -> None:
    assert off_border((1.5, 1.5), target=(0, 0), free=FREE_3X3) is None
    assert off_border((1.5, 1.2), target=(0, 0), free=FREE_3X3) is None, "0.2 cells off the tape"
