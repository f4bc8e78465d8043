"""Measure the firmware's calibration constants on the noise-free twin.

`python -m twin.calibrate` prints the quarter- and half-turn times (to a fraction of a tick)
and the effective drive speed that make a move end centred on the next cell, as one would
calibrate the real robot with a stopwatch and a tape measure. The values go into
assets/robot/robot.yaml and, in control ticks, into the `#define`s of
hardware/firmware/core/robot_core.c (a test keeps the two equal). Turns are timed by driving
the servos directly; the overshoot is measured on moves of the firmware core itself.
"""

from __future__ import annotations

import math

import numpy as np

from mazelab.directions import Direction
from mazelab.maze.model import INCH_M, Maze
from twin.core_firmware import CoreFirmware
from twin.params import load_robot_params
from twin.world import TwinConfig, TwinWorld

OPEN_MAZE = Maze(7, 7, (3, 3), ((0, 0),))


def _turn_error(ticks: int, quarters: int) -> float:
    """Mean yaw error [rad] after `ticks` control periods of a clockwise in-place turn of
    `quarters` quarters, then the firmware's settle."""
    world = TwinWorld(OPEN_MAZE, TwinConfig(noise_scale=0.0))
    fw = world.params.firmware
    try:
        errors = []
        for direction in Direction:
            world.place_robot((3, 3), direction.turned(-quarters))
            world.robot.set_commands(fw.turn_command, -fw.turn_command)
            for _ in range(ticks):
                world.step()
            world.robot.set_commands(0.0, 0.0)
            for _ in range(fw.settle_ticks):
                world.step()
            errors.append(math.remainder(world.true_pose()[2] - direction.yaw_rad, 2 * math.pi))
        return sum(errors) / len(errors)
    finally:
        world.close()


def turn_time_s(quarters: int) -> float:
    """The turn time, to a fraction of a tick: the yaw error is measured at whole tick counts
    and its zero crossing interpolated (the firmware spreads the fraction over its turns)."""
    prm = load_robot_params()
    tick_s = prm.time_step_s
    nominal = (
        prm.firmware.turn_time_half_s if quarters == 2 else prm.firmware.turn_time_per_quarter_s
    )
    base = math.floor(nominal / tick_s)
    errors = {n: _turn_error(n, quarters) for n in range(base - 2, base + 4)}
    for n in range(base - 2, base + 3):
        a, b = errors[n], errors[n + 1]
        if a > 0 >= b or a >= 0 > b:  # more ticks turn further: the error falls through zero
            return (n + a / (a - b)) * tick_s
    return min(errors, key=lambda n: abs(errors[n])) * tick_s


def overshoot_m() -> float:
    """Mean distance [m] past the next cell centre at the end of the firmware core's moves."""
    world = TwinWorld(OPEN_MAZE, TwinConfig(noise_scale=0.0))
    try:
        overshoots = []
        for direction in Direction:
            world.place_robot((3, 3), direction)
            firmware = CoreFirmware(world, np.random.default_rng(0), heading=direction)
            firmware.move(direction)
            x, y, _ = world.true_pose()
            cx, cy = OPEN_MAZE.cell_centre_m(direction.step((3, 3)))
            overshoots.append(
                (x - cx) * math.cos(direction.yaw_rad) + (y - cy) * math.sin(direction.yaw_rad)
            )
        return sum(overshoots) / len(overshoots)
    finally:
        world.close()


def main() -> None:
    """Print the measured constants and the core's residual overshoot."""
    fw = load_robot_params().firmware
    overshoot = overshoot_m()
    speed = fw.drive_speed_m_per_s * (fw.line_to_centre_m + overshoot) / fw.line_to_centre_m
    print(f"turn_time_per_quarter_s: {turn_time_s(1):.4f}")
    print(f"turn_time_half_s: {turn_time_s(2):.4f}")
    print(f"drive_speed_in_per_s: {speed / INCH_M:.3f}")
    print(f"overshoot of the firmware core's moves: {overshoot / INCH_M:+.3f} in")


if __name__ == "__main__":
    main()
