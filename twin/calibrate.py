"""Measure the firmware's calibration constants on the noise-free twin.

`python -m twin.calibrate` prints the quarter-turn time and the effective drive speed that
make a move end centred on the next cell, as one would calibrate the real robot with a tape
measure; the values go into assets/robot/robot.yaml.
"""

from __future__ import annotations

import dataclasses
import math

from mazelab.directions import Direction
from mazelab.maze.model import INCH_M, Maze
from twin.firmware import SimulatedFirmware
from twin.params import FirmwareParams, load_robot_params
from twin.world import RobotIO, TwinConfig, TwinWorld

OPEN_MAZE = Maze(7, 7, (3, 3), ((0, 0),))


def _turn_error(params: FirmwareParams, quarters: int) -> float:
    """Mean yaw error [rad] after turning `quarters` clockwise quarter turns in place."""
    world = TwinWorld(OPEN_MAZE, TwinConfig(noise_scale=0.0))
    try:
        errors = []
        for direction in Direction:
            start = direction.turned(-quarters)
            world.place_robot((3, 3), start)
            firmware = SimulatedFirmware(RobotIO(world), params, heading=start)
            firmware.turn(direction)
            errors.append(math.remainder(world.true_pose()[2] - direction.yaw_rad, 2 * math.pi))
        return sum(errors) / len(errors)
    finally:
        world.close()


def _overshoot(params: FirmwareParams) -> float:
    """Mean distance [m] past the next cell centre at the end of a straight move."""
    world = TwinWorld(OPEN_MAZE, TwinConfig(noise_scale=0.0))
    try:
        overshoots = []
        for direction in Direction:
            world.place_robot((3, 3), direction)
            firmware = SimulatedFirmware(RobotIO(world), params, heading=direction)
            firmware.move(direction)
            x, y, _ = world.true_pose()
            cx, cy = OPEN_MAZE.cell_centre_m(direction.step((3, 3)))
            overshoots.append(
                (x - cx) * math.cos(direction.yaw_rad) + (y - cy) * math.sin(direction.yaw_rad)
            )
        return sum(overshoots) / len(overshoots)
    finally:
        world.close()


def _fractional_turn(params: FirmwareParams, quarters: int, tick_s: float) -> float:
    """The turn time, to a fraction of a tick: the yaw error is measured at whole tick counts
    around the current value and the zero crossing interpolated (the firmware spreads the
    fraction over successive turns)."""
    field = "turn_time_half_s" if quarters == 2 else "turn_time_per_quarter_s"
    base = math.floor(getattr(params, field) / tick_s)
    errors = {}
    for n in range(base - 3, base + 5):
        errors[n] = _turn_error(dataclasses.replace(params, **{field: n * tick_s}), quarters)  # type: ignore[arg-type]
    for n in range(base - 3, base + 4):
        a, b = errors[n], errors[n + 1]
        if a > 0 >= b or a >= 0 > b:  # more ticks turn further: the error falls through zero
            return (n + a / (a - b)) * tick_s
    best = min(errors, key=lambda n: abs(errors[n]))
    return best * tick_s


def calibrate(params: FirmwareParams, rounds: int = 4) -> FirmwareParams:
    """The quarter- and half-turn tick counts with the smallest yaw error, then the drive speed
    that makes a move end on the next cell centre."""
    tick_s = load_robot_params().time_step_s
    params = dataclasses.replace(
        params, turn_time_per_quarter_s=_fractional_turn(params, 1, tick_s)
    )
    params = dataclasses.replace(params, turn_time_half_s=_fractional_turn(params, 2, tick_s))
    for _ in range(rounds):
        overshoot = _overshoot(params)
        params = dataclasses.replace(
            params,
            drive_speed_m_per_s=params.drive_speed_m_per_s
            * (params.line_to_centre_m + overshoot)
            / params.line_to_centre_m,
        )
    return params


def main() -> None:
    """Print the calibrated constants and the residual errors."""
    start = load_robot_params().firmware
    tuned = calibrate(start)
    print(f"turn_time_per_quarter_s: {tuned.turn_time_per_quarter_s:.4f}")
    print(f"turn_time_half_s: {tuned.turn_time_half_s:.4f}")
    print(f"drive_speed_in_per_s: {tuned.drive_speed_m_per_s / INCH_M:.3f}")
    print(
        f"residual: quarter turn {math.degrees(_turn_error(tuned, 1)):+.2f} deg, "
        f"half turn {math.degrees(_turn_error(tuned, 2)):+.2f} deg, "
        f"overshoot {_overshoot(tuned) / INCH_M:+.3f} in"
    )


if __name__ == "__main__":
    main()
