"""Save and restore a twin robot exactly: physics (a .bullet file), clocks, noise streams,
the firmware core's state and the link, so that a resumed run continues bit for bit."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

from mazelab.errors import ConfigError
from twin._pybullet import c_output_off, p
from twin.link_factory import TwinRobot


def snapshot(robot: TwinRobot, bullet_path: Path) -> dict[str, Any]:
    """Write the physics to `bullet_path` and return everything else as JSON-ready data.

    Call between commands: the robot must be idle (no move in progress).
    """
    world, link = robot.world, robot.link
    if robot.firmware.busy:
        raise RuntimeError("cannot snapshot the twin while a move is running")
    world.physics.saveBullet(str(bullet_path))
    return {
        "clock": world.clock.state_dict(),
        "steps": world.steps,
        **world.robot.servo_state(),
        "servo_rng": copy.deepcopy(world.servo_rng.bit_generator.state),
        "ir": world.ir_noise.state_dict(),
        "line": world.line_noise.state_dict(),
        "line_miss": world.line.state_dict(),
        "camera": world.camera_noise.state_dict(),
        "camera_flicker": world.camera_flicker.state_dict(),
        "firmware": robot.firmware.state_dict(),
        "link": link.state_dict(),
    }


def restore(robot: TwinRobot, state: dict[str, Any], bullet_path: Path) -> None:
    """Put a freshly built twin robot (same maze and config) into a snapshot's state."""
    world, link = robot.world, robot.link
    try:
        if not bullet_path.is_file():
            raise p.error("missing")
        with c_output_off(1):  # PyBullet prints "restoreState failed" before it raises
            world.physics.restoreState(fileName=str(bullet_path))
    except p.error:  # a missing, truncated or foreign .bullet file
        what = "is missing" if not bullet_path.exists() else "cannot be restored (damaged?)"
        raise ConfigError(
            "twin_bullet",
            f"the twin's physics {what}; this checkpoint cannot be resumed",
            allowed="the .bullet file the checkpoint names, as the run wrote it",
            source=str(bullet_path),
        ) from None
    world.clock.load_state_dict(state["clock"])
    world.steps = int(state["steps"])
    world.robot.load_servo_state(state)
    world.servo_rng.bit_generator.state = copy.deepcopy(state["servo_rng"])
    world.ir_noise.load_state_dict(state["ir"])
    world.line_noise.load_state_dict(state["line"])
    world.line.load_state_dict(state["line_miss"])
    world.camera_noise.load_state_dict(state["camera"])
    if "camera_flicker" in state:  # snapshots before camera profiles had no flicker
        world.camera_flicker.load_state_dict(state["camera_flicker"])
    robot.firmware.load_state_dict(state["firmware"])
    link.load_state_dict(state["link"])
