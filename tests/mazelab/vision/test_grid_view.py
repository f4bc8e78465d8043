"""Refusing a grid that runs past the frame: out of view when the tape runs off the frame
there (or fades out within a quarter cell of its side), a bad fit when it stops short."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from mazelab.vision.grid_trace import GridModel
from mazelab.vision.grid_view import CalibrationError, check_in_view
from mazelab.vision.lens import Lens

CELL_PX, ROWS, COLS = 20, 8, 8
FRAME_SHAPE = (200, 240)  # rows, columns


def model_at(left_px: float, top_px: float) -> GridModel:
    """A pinhole grid of CELL_PX cells whose north-west corner is at (left_px, top_px)."""
    homography = np.array([[CELL_PX, 0, left_px], [0, CELL_PX, top_px], [0, 0, 1]], float)
    return GridModel(homography, Lens.for_image(FRAME_SHAPE[1], FRAME_SHAPE[0]))


def tape_mask(left_px: int, top_px: int, visible_from_px: int) -> np.ndarray:
    """The grid's tape lines as a mask, drawn only right of column `visible_from_px`."""
    mask = np.zeros(FRAME_SHAPE, np.uint8)
    right, bottom = left_px + COLS * CELL_PX, top_px + ROWS * CELL_PX
    for k in range(COLS + 1):
        x = left_px + k * CELL_PX
        if x >= visible_from_px:
            cv2.line(mask, (x, top_px), (x, bottom), 1, 1)
    for k in range(ROWS + 1):
        y = top_px + k * CELL_PX
        cv2.line(mask, (max(left_px, visible_from_px), y), (right, y), 1, 1)
    return mask


def refusal(mask: np.ndarray, model: GridModel) -> str:
    frame = np.full(FRAME_SHAPE, 40, np.uint8)
    with pytest.raises(CalibrationError) as raised:
        check_in_view(frame, model, mask, ROWS, COLS)
    return str(raised.value)


@pytest.mark.parametrize("fades_px", [0, 2, 4], ids=["to the side", "2 px short", "4 px short"])
def test_tape_that_runs_off_the_frame_means_the_edge_is_out_of_view(fades_px: int) -> None:
    # the maze's west part is left of the frame; the tape seen fades within a quarter cell
    message = refusal(tape_mask(-30, 20, visible_from_px=fades_px), model_at(-30, 20))
    assert message.startswith("the grid's west edge is not in view"), message


def test_tape_that_stops_well_short_of_the_side_means_a_bad_fit() -> None:
    # the tape is all in view, from x = 30; the grid fitted reaches past the left side
    message = refusal(tape_mask(30, 20, visible_from_px=0), model_at(-30, 20))
    assert "but no tape does" in message, message
    assert "not in view" not in message, message


def grid_frame(homography: np.ndarray, rows: int, cols: int) -> np.ndarray:
    """Bright tape on dark floor along the grid `homography` maps (cells -> pixels)."""
    frame = np.full(FRAME_SHAPE, 30, np.uint8)
    corners = cv2.perspectiveTransform(
        np.array([[[0, 0], [cols, rows]]], np.float64), homography
    ).reshape(-1, 2)
    (x0, y0), (x1, y1) = np.rint(corners).astype(int)
    for k in range(cols + 1):
        x = round(x0 + k * (x1 - x0) / cols)
        cv2.line(frame, (x, y0), (x, y1), 220, 1)
    for k in range(rows + 1):
        y = round(y0 + k * (y1 - y0) / rows)
        cv2.line(frame, (x0, y), (x1, y), 220, 1)
    return frame


@pytest.mark.parametrize(
    ("wide_px", "tall_px", "refused"),
    [(20, 20, False), (24, 18, False), (30, 12, True), (12, 27, True)],
)
def test_a_grid_whose_cells_are_far_from_square_is_refused(
    wide_px: float, tall_px: float, refused: bool
) -> None:
    # a maze's cells are square: 12 × 18 cells fitted to tape of 18 × 12 stretch them so
    homography = np.array([[wide_px, 0, 10], [0, tall_px, 10], [0, 0, 1]], float)
    model = GridModel(homography, Lens.for_image(FRAME_SHAPE[1], FRAME_SHAPE[0]))
    rows, cols = 4, 6
    frame = grid_frame(homography, rows, cols)
    mask = (frame > 100).astype(np.uint8)
    if not refused:
        check_in_view(frame, model, mask, rows, cols)
        return
    with pytest.raises(CalibrationError, match="is it a 4x6 maze") as raised:
        check_in_view(frame, model, mask, rows, cols)
    aspect = max(wide_px / tall_px, tall_px / wide_px)
    assert f"cells {aspect:.2f} times as" in str(raised.value), str(raised.value)


def test_a_grid_fitted_a_row_off_inside_the_frame_says_what_may_have_pulled_it() -> None:
    # all the tape in view, the grid fitted one row south of it: its south edge on flat floor
    rows, cols = 4, 6
    tape = np.array([[20, 0, 10], [0, 20, 10], [0, 0, 1]], float)
    frame = grid_frame(tape, rows, cols)
    shifted = GridModel(
        tape @ np.array([[1, 0, 0], [0, 1, 1], [0, 0, 1]], float), model_at(0, 0).lens
    )
    with pytest.raises(CalibrationError) as raised:
        check_in_view(frame, shifted, (frame > 100).astype(np.uint8), rows, cols)
    message = str(raised.value)
    assert message.startswith("the fitted grid's south edge lies on flat floor"), message
    assert "no tape runs off the frame" in message, message
    assert "(is it a 4x6 maze, or does glare or a lit edge beside it pass for tape?)" in message
