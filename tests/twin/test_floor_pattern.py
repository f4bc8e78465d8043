"""The painted floor's tape shares against a raster of the tape, sampled point by point."""

from __future__ import annotations

import numpy as np

from mazelab.maze.io import load_maze
from twin.floor_pattern import FloorPattern

SAMPLES = 240  # per side of a spot: a share to within about 1/240


def raster_share(pattern: FloorPattern, x: float, y: float, half_m: float) -> float:
    """Share of the spot's sample points that lie on tape (any strip, inside its extent)."""
    offsets = (np.arange(SAMPLES) + 0.5) / SAMPLES * 2 * half_m - half_m
    xs, ys = np.meshgrid(x + offsets, y + offsets)
    half_w = pattern.tape_width_m / 2
    x_lines = pattern.x_min_m + pattern.cell_m * np.arange(pattern.cols + 1)
    y_lines = pattern.y_min_m + pattern.cell_m * np.arange(pattern.rows + 1)
    x_hi = pattern.x_min_m + pattern.cols * pattern.cell_m
    y_hi = pattern.y_min_m + pattern.rows * pattern.cell_m
    in_x = (xs >= pattern.x_min_m - half_w) & (xs <= x_hi + half_w)
    in_y = (ys >= pattern.y_min_m - half_w) & (ys <= y_hi + half_w)
    on_vertical = (np.abs(xs[..., None] - x_lines).min(axis=-1) <= half_w) & in_y
    on_horizontal = (np.abs(ys[..., None] - y_lines).min(axis=-1) <= half_w) & in_x
    return float((on_vertical | on_horizontal).mean())


def test_tape_shares_match_a_raster_of_the_tape() -> None:
    maze = load_maze("lab-6x6-6")
    pattern = FloorPattern.for_maze(maze)
    half_m = 0.0025  # the line sensor's spot
    rng = np.random.default_rng(7)
    cell = pattern.cell_m
    corners = [
        (pattern.x_min_m + i * cell, pattern.y_min_m + j * cell) for i in (0, 3, 6) for j in (0, 6)
    ]
    # spots anywhere, spots near a line or a crossing, spots round the grid's outer corners
    points = [
        tuple(rng.uniform(-maze.width_m / 2 - 0.01, maze.width_m / 2 + 0.01, 2)) for _ in range(40)
    ]
    points += [
        (cx + dx, cy + dy) for cx, cy in corners for dx, dy in rng.uniform(-0.006, 0.006, (6, 2))
    ]
    shares = pattern.white_fractions(points, half_m)
    on_tape = 0
    for (x, y), share in zip(points, shares, strict=True):
        expected = raster_share(pattern, x, y, half_m)
        on_tape += expected > 0
        assert abs(share - expected) < 0.01, (
            f"spot at ({x:.5f}, {y:.5f}) m: tape share {share:.4f}, the raster says {expected:.4f}"
        )
    assert on_tape >= 20, f"only {on_tape} spots touched tape: the test would not see a wrong share"
