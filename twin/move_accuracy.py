"""How far one MOVE of the firmware core ends from where it should, on the twin.

`python -m twin.move_accuracy` places the robot on random free cells of `lab-15x15`, each
time on the cell's centre facing the way its firmware believes, runs one MOVE toward a free
neighbour, and reports (mean, 95th percentile and largest) how far the robot ends off the
next centre's line across its way (lateral) and along it, and how far its heading is off:
after the timed turn, after squaring up on the tape, and at the end. A robot has 0.75 in
(19 mm) to spare on each side in a one-cell corridor, so the lateral figures say how many
moves along one line it can make before it scrapes.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from mazelab.directions import Cell, Direction
from mazelab.link.results import MoveOutcome
from mazelab.maze.io import load_maze
from twin.core_firmware import CoreFirmware
from twin.world import TwinConfig, TwinWorld

PH_TURN, PH_DRIVE = 2, 5  # the core's phases (robot_core.c) whose ends this reads


@dataclass(frozen=True)
class MoveError:
    """One MOVED's errors: headings [deg] after the turn, after squaring and at the end;
    the end's offset from the next centre [mm], across the way and along it."""

    turn_deg: float
    squared_deg: float
    final_deg: float
    lateral_mm: float
    along_mm: float


def move_errors(
    config: TwinConfig, moves: int, seed: int, maze_name: str = "lab-15x15"
) -> list[MoveError]:
    """The errors of up to `moves` MOVEs (those that end MOVED) from random free cells of
    the maze `maze_name`."""
    grid = load_maze(maze_name)
    world = TwinWorld(grid, config)
    firmware = CoreFirmware(world, np.random.default_rng(0))
    rng = np.random.default_rng(seed)
    free = [c for c in np.ndindex(grid.rows, grid.cols) if grid.is_free(c)]
    errors = []
    try:
        for _ in range(moves):
            cell: Cell = free[int(rng.integers(len(free)))]
            ways = [d for d in Direction if grid.is_free(d.step(cell))]
            way = ways[int(rng.integers(len(ways)))]
            world.place_robot(cell, firmware.heading)
            yaws = _phase_ends(firmware, way)
            if yaws is None:
                continue
            x_m, y_m, yaw = world.robot.pose()
            cx_m, cy_m = grid.cell_centre_m(way.step(cell))
            target = way.yaw_rad
            dx_m, dy_m = x_m - cx_m, y_m - cy_m
            errors.append(MoveError(
                _deg_off(yaws[0], target), _deg_off(yaws[1], target), _deg_off(yaw, target),
                1e3 * (-dx_m * math.sin(target) + dy_m * math.cos(target)),
                1e3 * (dx_m * math.cos(target) + dy_m * math.sin(target)),
            ))  # fmt: skip
    finally:
        world.close()
    return errors


def _phase_ends(firmware: CoreFirmware, way: Direction) -> tuple[float, float] | None:
    """Run one MOVE `way` tick by tick; the robot's yaw [rad] when its turn ended and when
    its squaring ended, or None if it did not end MOVED (or never squared up)."""
    ends: dict[int, float] = {}
    with firmware.active() as core:
        core.lib.core_start_move(int(way), 1, -1)
        phase = core.phase.value
    while phase != 0:
        firmware.tick()
        with firmware.active() as core:
            now, outcome = core.phase.value, core.outcome.value
        if now != phase and phase in (PH_TURN, PH_DRIVE):
            ends.setdefault(phase, firmware.world.robot.pose()[2])
        phase = now
    if outcome != MoveOutcome.MOVED or PH_DRIVE not in ends:
        return None
    return ends.get(PH_TURN, ends[PH_DRIVE]), ends[PH_DRIVE]


def _deg_off(yaw_rad: float, target_rad: float) -> float:
    return math.degrees((yaw_rad - target_rad + math.pi) % (2 * math.pi) - math.pi)


def summary_line(errors: list[MoveError]) -> str:
    """Mean |error|, 95th percentile and largest of each figure, one line."""
    parts = []
    for name, unit in (("turn_deg", "°"), ("squared_deg", "°"), ("final_deg", "°"),
                       ("lateral_mm", " mm"), ("along_mm", " mm")):  # fmt: skip
        values = np.abs([getattr(e, name) for e in errors])
        label = name.rsplit("_", 1)[0]
        parts.append(f"{label} {values.mean():.1f}/{np.percentile(values, 95):.1f}/"
                     f"{values.max():.1f}{unit}")  # fmt: skip
    return f"{len(errors)} moves, mean/p95/max: " + ", ".join(parts)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--moves", type=int, default=150, help="moves a seed (default 150)")
    parser.add_argument("--seeds", type=int, default=2, help="seeds 1..N (default 2)")
    args = parser.parse_args()
    conditions = {
        "no noise": TwinConfig(noise_scale=0.0),
        "default noise": TwinConfig(),
        "noise x2": TwinConfig(noise_scale=2.0),
        "3% servo drift": TwinConfig(drift=0.03),
    }
    for name, config in conditions.items():
        errors = []
        for seed in range(1, args.seeds + 1):
            errors += move_errors(dataclasses.replace(config, seed=seed), args.moves, seed)
        print(f"{name:15s} {summary_line(errors)}")


if __name__ == "__main__":
    main()
