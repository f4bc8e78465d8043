"""The painted floor: black plywood with ¼-inch white tape on every cell border.

The camera sees the tape as geometry in the scene; the line sensor cannot (rays do not see
paint), so it reads the same pattern from here.
"""

from __future__ import annotations

from dataclasses import dataclass

from mazelab.maze.model import INCH_M, Maze

TAPE_WIDTH_M = 0.25 * INCH_M


@dataclass(frozen=True)
class FloorPattern:
    """Tape lines at x = x_min + k·cell (k = 0..cols) and y = y_min + k·cell (k = 0..rows)."""

    x_min_m: float
    y_min_m: float
    cell_m: float
    cols: int
    rows: int
    tape_width_m: float = TAPE_WIDTH_M

    @classmethod
    def for_maze(cls, maze: Maze) -> FloorPattern:
        """The pattern under a maze's grid (centred on the origin)."""
        return cls(-maze.width_m / 2, -maze.height_m / 2, maze.cell_size_m, maze.cols, maze.rows)

    def white_fraction(self, x_m: float, y_m: float, half_m: float) -> float:
        """Share of the square [x ± half, y ± half] covered by tape (0 black .. 1 white)."""
        half_w = self.tape_width_m / 2
        side = 2 * half_m
        x_end = self.x_min_m + self.cols * self.cell_m
        y_end = self.y_min_m + self.rows * self.cell_m
        in_x = _overlap(x_m - half_m, x_m + half_m, self.x_min_m - half_w, x_end + half_w) / side
        in_y = _overlap(y_m - half_m, y_m + half_m, self.y_min_m - half_w, y_end + half_w) / side
        vertical = _nearest_strip(x_m, half_m, half_w, self.x_min_m, self.cell_m, self.cols) * in_y
        horizontal = (
            _nearest_strip(y_m, half_m, half_w, self.y_min_m, self.cell_m, self.rows) * in_x
        )
        return min(1.0, vertical + horizontal - vertical * horizontal)


def _nearest_strip(
    a_m: float, half_m: float, half_w: float, origin: float, cell: float, count: int
) -> float:
    """Share of [a ± half] covered by the nearest strip centred at origin + k·cell (0 ≤ k ≤ count).

    A spot narrower than a cell can overlap only the nearest strip.
    """
    k = min(count, max(0, round((a_m - origin) / cell)))
    centre = origin + k * cell
    return _overlap(a_m - half_m, a_m + half_m, centre - half_w, centre + half_w) / (2 * half_m)


def _overlap(a0: float, a1: float, b0: float, b1: float) -> float:
    return max(0.0, min(a1, b1) - max(a0, b0))
