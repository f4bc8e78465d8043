"""The painted floor: black plywood with ¼-inch white tape on every cell border.

The camera sees the tape as geometry in the scene; the line sensor cannot (rays do not see
paint), so it reads the same pattern from here.
"""

from __future__ import annotations

from collections.abc import Sequence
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
        return self.white_fractions(((x_m, y_m),), half_m)[0]

    def white_fractions(self, points: Sequence[tuple[float, float]], half_m: float) -> list[float]:
        """`white_fraction` of a square spot of half-side `half_m` at each (x, y) point.

        A spot narrower than a cell can overlap only the nearest strip of each direction: its
        share is the vertical strip's piece (clipped to the grid's extent in y) plus the
        horizontal one's (clipped in x) less their crossing, which lies inside both extents.
        Written out inline: the line sensor calls it every control tick of a drive.
        """
        cell, cols, rows = self.cell_m, self.cols, self.rows
        x_min, y_min = self.x_min_m, self.y_min_m
        reach = self.tape_width_m / 2 + half_m + 1e-12  # a spot centred farther misses a strip
        shares = []
        for x, y in points:
            k = round((x - x_min) / cell)
            centre_x = x_min + (0 if k < 0 else cols if k > cols else k) * cell
            k = round((y - y_min) / cell)
            centre_y = y_min + (0 if k < 0 else rows if k > rows else k) * cell
            near_x, near_y = abs(x - centre_x) < reach, abs(y - centre_y) < reach
            if near_x or near_y:
                shares.append(self._share(x, y, half_m, centre_x, centre_y, near_x, near_y))
            else:  # most ticks: bare floor, no overlaps to work out
                shares.append(0.0)
        return shares

    def _share(
        self, x: float, y: float, half_m: float, centre_x: float, centre_y: float,
        near_x: bool, near_y: bool,
    ) -> float:  # fmt: skip
        """The tape's share of a spot near the strips through (centre_x, ·) and (·, centre_y)."""
        half_w = self.tape_width_m / 2
        side = 2 * half_m
        x_lo, x_hi = self.x_min_m - half_w, self.x_min_m + self.cols * self.cell_m + half_w
        y_lo, y_hi = self.y_min_m - half_w, self.y_min_m + self.rows * self.cell_m + half_w
        x0, x1, y0, y1 = x - half_m, x + half_m, y - half_m, y + half_m
        across = along = vertical = horizontal = 0.0  # the strips' widths in the spot
        if near_x:
            across = _overlap(x0, x1, centre_x - half_w, centre_x + half_w) / side
            vertical = across * _overlap(y0, y1, y_lo, y_hi) / side
        if near_y:
            along = _overlap(y0, y1, centre_y - half_w, centre_y + half_w) / side
            horizontal = along * _overlap(x0, x1, x_lo, x_hi) / side
        share = vertical + horizontal - across * along
        return 1.0 if share > 1.0 else share


def _overlap(a0: float, a1: float, b0: float, b1: float) -> float:
    """Length of [a0, a1] ∩ [b0, b1] (0 when they are apart)."""
    length = (a1 if a1 < b1 else b1) - (a0 if a0 > b0 else b0)
    return length if length > 0.0 else 0.0
