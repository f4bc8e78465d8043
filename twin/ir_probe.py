"""IR characterisation on the twin: detection probability against distance for a surface,
the measurement behind the sensor-noise studies (and the sensor tests)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from mazelab.directions import Direction
from mazelab.maze.model import INCH_M, Maze, Obstacle, Surface
from twin.world import TwinConfig, TwinWorld

PROBE_DISTANCES_IN = (0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0)


def probe_maze(surface: Surface = "smooth") -> Maze:
    """A 7x3 corridor with one cube at the north end of the middle column."""
    return Maze(7, 3, (6, 1), ((6, 0),), (Obstacle((0, 1), surface),))


def place_facing_cube(world: TwinWorld, gap_in: float) -> None:
    """Robot in the middle column of `probe_maze` facing north, its front IR window `gap_in`
    from the cube's face."""
    face_y = world.maze.cell_centre_m((0, 1))[1] - world.maze.cell_size_m / 2
    centre_y = face_y - gap_in * INCH_M - world.params.ir.mount_radius_m
    cell = world.maze.cell_at_m(0.0, centre_y)
    if cell is None:
        raise ValueError(f"gap {gap_in} in does not fit the probe corridor")
    cx, cy = world.maze.cell_centre_m(cell)
    world.place_robot(cell, Direction.N, offset_m=(0.0 - cx, centre_y - cy))


def front_detection_rate(world: TwinWorld, readings: int) -> float:
    """Share of `readings` front-IR readings that report an obstacle."""
    return float(np.mean([world.read_ir().detected[0] for _ in range(readings)]))


@dataclass(frozen=True)
class DetectionCurve:
    """Front-IR detection probability at each distance (inches) for one surface."""

    surface: str
    roughness_scale: float
    distances_in: tuple[float, ...]
    rates: tuple[float, ...]
    readings: int
    neighbour_gap_in: float  # a cube in the next cell, seen from a cell centre
    false_negative: float  # misses at that gap
    false_positive: float  # detections with nothing within range


def detection_curve(
    surface: Surface,
    roughness_scale: float = 1.0,
    seed: int = 0,
    distances_in: Sequence[float] = PROBE_DISTANCES_IN,
    readings: int = 200,
    noise_scale: float = 1.0,
) -> DetectionCurve:
    """Measure the curve on a fresh probe twin (its own seeded noise)."""
    config = TwinConfig(seed=seed, noise_scale=noise_scale, roughness_scale=roughness_scale)
    world = TwinWorld(probe_maze(surface), config)
    try:
        rates = []
        for gap in distances_in:
            place_facing_cube(world, gap)
            rates.append(front_detection_rate(world, readings))
        neighbour_gap = (
            world.maze.cell_size_m / 2 / INCH_M - world.params.ir.mount_radius_m / INCH_M
        )
        place_facing_cube(world, neighbour_gap)
        false_negative = 1.0 - front_detection_rate(world, readings)
        world.place_robot((6, 1), Direction.N)  # the cube is five cells away
        false_positive = front_detection_rate(world, readings)
    finally:
        world.close()
    return DetectionCurve(
        surface, roughness_scale, tuple(distances_in), tuple(rates), readings,
        round(neighbour_gap, 3), false_negative, false_positive,
    )  # fmt: skip
