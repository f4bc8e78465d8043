"""Where on the floor nothing solid stands within a given distance: the touch sensor's shortcut.

The bumper can press on a cube or a border only when one is within its reach of the robot's
centre. Asking PyBullet for the bumper's contacts costs about a tenth of a physics step, and
most control ticks of a drive happen where no cube or border is that near, so the touch
sensor first asks this map, which answers from the maze's geometry alone.
"""

from __future__ import annotations

import math

from mazelab.maze.model import Maze

Corner = tuple[float, float]
Span = tuple[float, float, float, float, tuple[Corner, ...]]  # x lo, x hi, y lo, y hi, corners


class ObstacleClearance:
    """For each free cell, the centre positions at least `clearance_m` from every cube and
    from the borders (the grid's edge): a span in x and in y, less a disc around each corner
    shared with a blocked diagonal neighbour whose two sides are open.

    Only the eight neighbours can be that near when `clearance_m` is under a cell; a larger
    clearance is refused.
    """

    def __init__(self, maze: Maze, clearance_m: float) -> None:
        if not 0.0 < clearance_m < maze.cell_size_m:
            raise ValueError(f"clearance {clearance_m} m: expected 0 < clearance < one cell")
        self.clearance_m = clearance_m
        self._x_min_m = -maze.width_m / 2
        self._y_max_m = maze.height_m / 2
        self._cell_m = maze.cell_size_m
        self._rows, self._cols = maze.rows, maze.cols
        self._spans: list[Span | None] = [
            self._span(maze, (row, col)) for row in range(maze.rows) for col in range(maze.cols)
        ]

    def is_clear(self, x_m: float, y_m: float) -> bool:
        """Whether (x, y) [m] lies at least the clearance from every cube and border."""
        col = math.floor((x_m - self._x_min_m) / self._cell_m)
        row = math.floor((self._y_max_m - y_m) / self._cell_m)
        if not (0 <= row < self._rows and 0 <= col < self._cols):
            return False
        span = self._spans[row * self._cols + col]
        if span is None:
            return False
        x_lo, x_hi, y_lo, y_hi, corners = span
        if not (x_lo <= x_m <= x_hi and y_lo <= y_m <= y_hi):
            return False
        reach_sq = self.clearance_m * self.clearance_m
        return all((x_m - cx) ** 2 + (y_m - cy) ** 2 >= reach_sq for cx, cy in corners)

    def _span(self, maze: Maze, cell: tuple[int, int]) -> Span | None:
        """The clear part of `cell` (None: none of it, or the cell is blocked)."""
        row, col = cell
        if not maze.is_free(cell):
            return None

        def solid(d_row: int, d_col: int) -> bool:
            near = (row + d_row, col + d_col)
            return not maze.in_bounds(near) or not maze.is_free(near)  # off the grid: a border

        west = self._x_min_m + col * self._cell_m
        north = self._y_max_m - row * self._cell_m
        east, south = west + self._cell_m, north - self._cell_m
        keep = self.clearance_m
        x_lo, x_hi = west + (keep if solid(0, -1) else 0.0), east - (keep if solid(0, 1) else 0.0)
        y_lo, y_hi = south + (keep if solid(1, 0) else 0.0), north - (keep if solid(-1, 0) else 0.0)
        if x_lo > x_hi or y_lo > y_hi:
            return None
        corners = tuple(
            (east if d_col > 0 else west, south if d_row > 0 else north)
            for d_row in (-1, 1)
            for d_col in (-1, 1)
            if solid(d_row, d_col) and not solid(d_row, 0) and not solid(0, d_col)
        )
        return (x_lo, x_hi, y_lo, y_hi, corners)
