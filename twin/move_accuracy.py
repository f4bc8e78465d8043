"""How far one MOVE of the firmware core ends from where it should, on the twin.

`python -m twin.move_accuracy` places the robot on random free cells of `lab-15x15`, each
time on the cell's centre facing the way its firmware believes, runs one MOVE toward a free
neighbour, and reports (mean, 95th percentile and largest) how far the robot ends off the
next centre's line across its way (lateral) and along it, and how far its heading is off:
after the timed turn, after squaring up on the tape, and at the end. A robot has 0.75 in
(19 mm) to spare on each side in a one-cell corridor, so the lateral figures say how many
moves along one line it can make before it scrapes.

`--walk` instead drives the robot on a random walk, each MOVE from where the last one ended,
so that each move's errors carry into the next, as in a run: it reports how far each move
ends off its centre's line and its heading, how often the robot strayed (more than 12 mm off
its centre or 6° askew: then it is set back on the centre, as the host's recentring or a hand
would) and the trim the firmware learned for its servos. `--walk --reboot-every N` switches
the robot off and on every N moves: the trim survives a reboot, not a new download.
"""

from __future__ import annotations

import argparse
import math
from dataclasses import dataclass, replace
from functools import partial

import numpy as np

from mazelab.directions import Cell, Direction
from mazelab.link.results import MoveOutcome
from mazelab.maze.io import load_maze
from twin.core_firmware import CoreFirmware
from twin.world import TwinConfig, TwinWorld

PH_TURN, PH_DRIVE = 2, 5  # the core's phases (robot_core.c) whose ends this reads
STRAY_MM, STRAY_DEG = 12.0, 6.0  # a walk sets the robot back on its centre beyond these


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
                *_across_and_along_mm(dx_m, dy_m, target),
            ))  # fmt: skip
    finally:
        world.close()
    return errors


@dataclass(frozen=True)
class WalkErrors:
    """A walk's MOVEDs: each end's offset across its way [mm] and heading error [deg]
    (signed: left of the way, counter-clockwise), the times the robot strayed, and the
    firmware's trim at the end [per mille]."""

    lateral_mm: list[float]
    heading_deg: list[float]
    strays: int
    trim_per_mille: int


def walk_errors(
    config: TwinConfig,
    moves: int,
    seed: int,
    maze_name: str = "lab-15x15",
    stray_mm: float = STRAY_MM,
    stray_deg: float = STRAY_DEG,
    power_cycle_every: int = 0,
    reload: bool = False,
) -> WalkErrors:
    """`moves` MOVEs of a random walk through free neighbours of `maze_name`'s cells, from its
    start; after a move that ends more than `stray_mm` off its centre (either axis) or
    `stray_deg` askew, or does not end MOVED, the robot is set back on the centre. Every
    `power_cycle_every` moves (0: never) the robot is switched off and on, and set square on
    its cell: a reboot that keeps the trim, or with `reload` a new download that has none."""
    grid = load_maze(maze_name)
    world = TwinWorld(grid, config)
    firmware = CoreFirmware(world, np.random.default_rng(0))
    rng = np.random.default_rng(seed)
    cell: Cell = grid.start
    world.place_robot(cell, firmware.heading)
    lateral, heading, strays = [], [], 0
    try:
        for k in range(moves):
            if power_cycle_every and k and k % power_cycle_every == 0:
                if reload:
                    firmware = CoreFirmware(world, np.random.default_rng(k))
                else:
                    firmware.reboot()
                world.place_robot(cell, firmware.heading)
            ways = [d for d in Direction if grid.is_free(d.step(cell))]
            way = ways[int(rng.integers(len(ways)))]
            if firmware.move(way).outcome is not MoveOutcome.MOVED:
                strays += 1
                world.place_robot(cell, firmware.heading)
                continue
            cell = way.step(cell)
            x_m, y_m, yaw = world.robot.pose()
            cx_m, cy_m = grid.cell_centre_m(cell)
            dx_m, dy_m = x_m - cx_m, y_m - cy_m
            lateral.append(_across_and_along_mm(dx_m, dy_m, way.yaw_rad)[0])
            heading.append(_deg_off(yaw, way.yaw_rad))
            if 1e3 * max(abs(dx_m), abs(dy_m)) > stray_mm or abs(heading[-1]) > stray_deg:
                strays += 1
                world.place_robot(cell, firmware.heading)
        trim = firmware.trim_per_mille
    finally:
        world.close()
    return WalkErrors(lateral, heading, strays, trim)


def walk_line(walks: list[WalkErrors]) -> str:
    """Strays, lateral and heading (mean and 95th percentile of the size) and trims, one line."""
    lateral = np.array([v for w in walks for v in w.lateral_mm])
    heading = np.array([v for w in walks for v in w.heading_deg])
    return (
        f"{len(lateral)} moves, strayed {sum(w.strays for w in walks)} times; lateral mean "
        f"{lateral.mean():+.1f} mm, p95 {np.percentile(np.abs(lateral), 95):.1f} mm; heading "
        f"mean {heading.mean():+.1f}°, p95 {np.percentile(np.abs(heading), 95):.1f}°; trim "
        + ", ".join(f"{w.trim_per_mille:+d}" for w in walks)
        + " per mille"
    )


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


def _across_and_along_mm(dx_m: float, dy_m: float, way_rad: float) -> tuple[float, float]:
    """An offset (east, north) [m] from a centre as (left of the way, along it) [mm]."""
    across = -dx_m * math.sin(way_rad) + dy_m * math.cos(way_rad)
    return 1e3 * across, 1e3 * (dx_m * math.cos(way_rad) + dy_m * math.sin(way_rad))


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


def _walks(moves: int, seeds: int, reboot_every: int) -> None:
    """Print the walks' lines: with the default noise and ±3% servo drift; with
    `reboot_every`, each after reboots (the trim kept) and after new downloads (none)."""
    walks = {
        "default noise": TwinConfig(),
        "3% servo drift": TwinConfig(drift=0.03),
        "-3% servo drift": TwinConfig(drift=-0.03),
    }
    cycles = {"": False} if not reboot_every else {", rebooted": False, ", reloaded": True}
    for name, config in walks.items():
        for cycle, reload in cycles.items():
            walk = partial(walk_errors, power_cycle_every=reboot_every, reload=reload)
            runs = [walk(replace(config, seed=s), moves, s) for s in range(1, seeds + 1)]
            print(f"{name + cycle:26s} {walk_line(runs)}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--moves", type=int, default=150, help="moves a seed (default 150)")
    parser.add_argument("--seeds", type=int, default=2, help="seeds 1..N (default 2)")
    parser.add_argument("--walk", action="store_true", help="a random walk, errors carried")
    parser.add_argument("--reboot-every", type=int, default=0, metavar="N",
                        help="walk: switch the robot off and on every N moves, and compare "
                        "the trim kept with a new download's (default 0: never)")  # fmt: skip
    args = parser.parse_args()
    if args.walk:
        _walks(args.moves, args.seeds, args.reboot_every)
        return
    conditions = {
        "no noise": TwinConfig(noise_scale=0.0),
        "default noise": TwinConfig(),
        "noise x2": TwinConfig(noise_scale=2.0),
        "3% servo drift": TwinConfig(drift=0.03),
    }
    for name, config in conditions.items():
        errors = []
        for seed in range(1, args.seeds + 1):
            errors += move_errors(replace(config, seed=seed), args.moves, seed)
        print(f"{name:15s} {summary_line(errors)}")


if __name__ == "__main__":
    main()
