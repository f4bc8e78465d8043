"""Refusing a grid its outer crossings pulled off: the fit to every crossing against the
fit to the inner crossings alone, on crossings made from a known homography."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from mazelab.vision.grid_precision import (
    MAX_INNER_GAP_CELLS,
    check_inner_fit,
    inner_fit_gap_cells,
)
from mazelab.vision.grid_view import CalibrationError

ROWS, COLS, CELL_PX = 6, 6, 13.0
TRUE = np.array([[CELL_PX, 0.8, 120.0], [-0.5, CELL_PX, 80.0], [0.0004, 0.0002, 1.0]])


def crossings(rows: int = ROWS, cols: int = COLS) -> tuple[np.ndarray, np.ndarray]:
    """Every crossing of a rows × cols grid: floor (cells) and where TRUE maps it [px]."""
    floor = np.array([(x, y) for y in range(rows + 1) for x in range(cols + 1)], np.float32)
    ideal = cv2.perspectiveTransform(floor.reshape(-1, 1, 2).astype(np.float64), TRUE)
    return floor, ideal.reshape(-1, 2).astype(np.float32)


def fitted(floor: np.ndarray, ideal: np.ndarray) -> np.ndarray:
    homography, _ = cv2.findHomography(floor, ideal, 0)
    return homography


def pulled_outward(
    floor: np.ndarray, ideal: np.ndarray, by_cells: float, rows: int = ROWS, cols: int = COLS
) -> np.ndarray:
    """`ideal` with the outer crossings moved `by_cells` away from the grid's centre (a
    border's bright edge taken for the outer tape)."""
    x, y = floor[:, 0], floor[:, 1]
    outer = (x == 0) | (x == cols) | (y == 0) | (y == rows)
    centre = ideal.mean(axis=0)
    away = ideal - centre
    away /= np.linalg.norm(away, axis=1, keepdims=True)
    moved = ideal.copy()
    moved[outer] += by_cells * CELL_PX * away[outer]
    return moved


def test_crossings_that_all_agree_leave_no_gap() -> None:
    floor, ideal = crossings()
    gap = check_inner_fit(floor, ideal, fitted(floor, ideal), ROWS, COLS)
    assert gap is not None
    assert gap < 1e-4, f"the two fits of one exact grid lie {gap} cells apart"


def test_outer_crossings_pulled_a_fifth_of_a_cell_are_refused() -> None:
    floor, ideal = crossings()
    pulled = pulled_outward(floor, ideal, 0.2)
    gap = inner_fit_gap_cells(floor, pulled, fitted(floor, pulled), ROWS, COLS)
    assert gap is not None
    assert gap > MAX_INNER_GAP_CELLS, f"pulled by 0.2 cells, the fits part by only {gap:.3f}"
    with pytest.raises(CalibrationError, match=r"lie up to \d\.\d\d cells apart") as refused:
        check_inner_fit(floor, pulled, fitted(floor, pulled), ROWS, COLS)
    assert f"(allowed: {MAX_INNER_GAP_CELLS})" in str(refused.value)
    assert "\n" not in str(refused.value)


def test_outer_crossings_pulled_a_fiftieth_of_a_cell_pass() -> None:
    floor, ideal = crossings()
    pulled = pulled_outward(floor, ideal, 0.02)
    gap = check_inner_fit(floor, pulled, fitted(floor, pulled), ROWS, COLS)
    assert gap is not None
    assert gap < MAX_INNER_GAP_CELLS / 2, f"pulled by 0.02 cells, the fits part by {gap:.3f}"


def test_the_gap_is_where_the_inner_fit_puts_the_true_grid() -> None:
    # the inner crossings are exact, so the inner fit is TRUE: the gap is the full fit's error
    floor, ideal = crossings()
    pulled = pulled_outward(floor, ideal, 0.2)
    full = fitted(floor, pulled)
    grid = floor.reshape(-1, 1, 2).astype(np.float64)
    error_px = np.linalg.norm(
        cv2.perspectiveTransform(grid, full) - cv2.perspectiveTransform(grid, TRUE), axis=2
    )
    gap = inner_fit_gap_cells(floor, pulled, full, ROWS, COLS)
    assert gap == pytest.approx(float(error_px.max()) / CELL_PX, rel=0.05)


def test_a_maze_with_too_few_inner_crossings_is_not_judged() -> None:
    floor, ideal = crossings(rows=3, cols=3)  # four inner crossings
    pulled = pulled_outward(floor, ideal, 0.3, rows=3, cols=3)
    assert inner_fit_gap_cells(floor, pulled, fitted(floor, pulled), 3, 3) is None
