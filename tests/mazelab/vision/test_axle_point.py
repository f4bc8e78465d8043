"""The disc's lean taken off: the axle's floor point from the disc's and the heading."""

from __future__ import annotations

import pytest

from mazelab.directions import Direction
from mazelab.vision.detect_disc import axle_floor_point, border_margin
from mazelab.vision.types import DISC_AHEAD_M

CELL_M = 6 * 0.0254


@pytest.mark.parametrize(
    ("heading", "axle_from_disc_m"),
    [
        # the disc leans back (DISC_AHEAD_M < 0): the axle is that far ahead of it, on the
        # floor's axes x east and y south
        (Direction.E, (-DISC_AHEAD_M, 0.0)),
        (Direction.W, (DISC_AHEAD_M, 0.0)),
        (Direction.N, (0.0, DISC_AHEAD_M)),
        (Direction.S, (0.0, -DISC_AHEAD_M)),
    ],
)
def test_the_axle_lies_ahead_of_a_disc_that_leans_back(
    heading: Direction, axle_from_disc_m: tuple[float, float]
) -> None:
    disc = (3.5, 7.25)
    x, y = axle_floor_point(disc, CELL_M, heading.yaw_rad)
    want = (disc[0] + axle_from_disc_m[0] / CELL_M, disc[1] + axle_from_disc_m[1] / CELL_M)
    assert x == pytest.approx(want[0], abs=1e-12), f"{heading.name}: x {x}, want {want[0]}"
    assert y == pytest.approx(want[1], abs=1e-12), f"{heading.name}: y {y}, want {want[1]}"


def test_border_margin_is_the_distance_to_the_nearest_grid_line() -> None:
    assert border_margin((3.5, 7.5)) == pytest.approx(0.5)
    assert border_margin((3.02, 7.5)) == pytest.approx(0.02)
    assert border_margin((3.5, 6.99)) == pytest.approx(0.01)
