"""Refusing a grid whose inner lines run between the tapes (a fit warped onto the tape):
the share of the lines between free cells that shows tape, against a drawn grid."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from mazelab.vision.grid_trace import GridModel
from mazelab.vision.grid_view import (
    MIN_ON_TAPE,
    CalibrationError,
    check_lines_on_tape,
    on_tape_share,
)
from mazelab.vision.lens import Lens

CELL_PX, ROWS, COLS, LEFT_PX, TOP_PX = 24, 6, 7, 20, 16
FRAME_SHAPE = (200, 240)  # rows, columns


def model(cell_px: float = CELL_PX, left_px: float = LEFT_PX, top_px: float = TOP_PX) -> GridModel:
    """A pinhole grid of `cell_px` cells whose north-west corner is at (left_px, top_px)."""
    homography = np.array([[cell_px, 0, left_px], [0, cell_px, top_px], [0, 0, 1]], float)
    return GridModel(homography, Lens.for_image(FRAME_SHAPE[1], FRAME_SHAPE[0]))


def maze_frame(blocked: np.ndarray) -> np.ndarray:
    """Tape 2 px wide on dark floor along the true grid, each cube a slightly lighter square
    a little larger than its cell (it hides the tape round it)."""
    frame = np.full(FRAME_SHAPE, 25, np.uint8)
    for k in range(COLS + 1):
        x = LEFT_PX + k * CELL_PX
        cv2.line(frame, (x, TOP_PX), (x, TOP_PX + ROWS * CELL_PX), 210, 2)
    for k in range(ROWS + 1):
        y = TOP_PX + k * CELL_PX
        cv2.line(frame, (LEFT_PX, y), (LEFT_PX + COLS * CELL_PX, y), 210, 2)
    for row, col in zip(*np.nonzero(blocked), strict=True):
        x, y = LEFT_PX + col * CELL_PX, TOP_PX + row * CELL_PX
        cv2.rectangle(frame, (x - 2, y - 2), (x + CELL_PX + 2, y + CELL_PX + 2), 45, -1)
    return frame


def cubes() -> np.ndarray:
    blocked = np.zeros((ROWS, COLS), bool)
    blocked[[1, 2, 2, 4], [1, 1, 4, 5]] = True
    return blocked


def test_the_true_grid_lies_on_the_tape() -> None:
    blocked = cubes()
    share = on_tape_share(maze_frame(blocked), model(), blocked)
    assert share is not None
    assert share >= 0.85, share  # the cubes overlap some ends
    check_lines_on_tape(maze_frame(blocked), model(), blocked)


def test_the_cubes_hide_tape_that_the_share_leaves_out() -> None:
    # counted with the sides beside the cubes too, the true grid shows less tape
    blocked = cubes()
    frame = maze_frame(blocked)
    with_cubes = on_tape_share(frame, model(), np.zeros_like(blocked))
    without = on_tape_share(frame, model(), blocked)
    assert with_cubes is not None
    assert without is not None
    assert with_cubes < without - 0.1, (with_cubes, without)


@pytest.mark.parametrize(
    ("wrong", "how"),
    [
        (model(left_px=LEFT_PX + CELL_PX / 2), "half a cell east"),
        (model(left_px=LEFT_PX + CELL_PX / 3, top_px=TOP_PX + CELL_PX / 3), "a third south-east"),
        (model(cell_px=CELL_PX * 0.85, left_px=LEFT_PX + 8), "cells too small"),
    ],
    ids=["shifted half a cell", "shifted a third", "scaled"],
)
def test_a_grid_between_the_tapes_is_refused(wrong: GridModel, how: str) -> None:
    blocked = cubes()
    frame = maze_frame(blocked)
    share = on_tape_share(frame, wrong, blocked)
    assert share is not None
    assert share < MIN_ON_TAPE, (how, share)
    with pytest.raises(CalibrationError, match="inner lines lie on the tape along only") as raised:
        check_lines_on_tape(frame, wrong, blocked)
    assert f"allowed: at least {100 * MIN_ON_TAPE:.0f}%" in str(raised.value), str(raised.value)


def test_a_grid_without_free_inner_sides_is_not_judged() -> None:
    blocked = np.ones((ROWS, COLS), bool)
    assert on_tape_share(maze_frame(blocked), model(), blocked) is None
    check_lines_on_tape(maze_frame(blocked), model(), blocked)  # nothing to judge: no refusal
