"""Save and restore a twin robot exactly: physics (a .bullet file), clocks, noise streams,
the firmware core's state and the link, so that a resumed run continues bit for bit."""

from __future__ import annotations

import copy
from collections import deque
from pathlib import Path
from typing import Any

import numpy as np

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
    p.saveBullet(str(bullet_path), physicsClientId=world.client)
    clock = world.clock
    return {
        "clock": [clock._ticks, clock._tick_s, clock._offset_s],
        "steps": world.steps,
        "gains": list(map(float, world.robot.gains)),
        "command": list(world.robot._command),
        "speed": list(world.robot._speed),
        "servo_rng": copy.deepcopy(world.servo_rng.bit_generator.state),
        "ir": world.ir_noise.state_dict(),
        "line": world.line_noise.state_dict(),
        "line_miss": [
            world.line_miss_draws.state_dict(),
            world.line.crossing,
            world.line.blind,
            world.line.missed,
        ],
        "camera": world.camera_noise.state_dict(),
        "camera_flicker": world.camera_flicker.state_dict(),
        "firmware": robot.firmware.state_dict(),
        "link": {
            "queues": {way: [[t, b] for t, b in q] for way, q in link._queues.items()},
            "free_at": dict(link._free_at),
            "robot_flush_at": link._robot_flush_at,
            "dead": link._dead,
            "rng": copy.deepcopy(link.rng.bit_generator.state),
        },
    }


def restore(robot: TwinRobot, state: dict[str, Any], bullet_path: Path) -> None:
    """Put a freshly built twin robot (same maze and config) into a snapshot's state."""
    world, link = robot.world, robot.link
    try:
        if not bullet_path.is_file():
            raise p.error("missing")
        with c_output_off(1):  # PyBullet prints "restoreState failed" before it raises
            p.restoreState(fileName=str(bullet_path), physicsClientId=world.client)
    except p.error:  # a missing, truncated or foreign .bullet file
        what = "is missing" if not bullet_path.exists() else "cannot be restored (damaged?)"
        raise ConfigError(
            "twin_bullet",
            f"the twin's physics {what}; this checkpoint cannot be resumed",
            allowed="the .bullet file the checkpoint names, as the run wrote it",
            source=str(bullet_path),
        ) from None
    ticks, tick_s, offset = state["clock"]
    world.clock._ticks, world.clock._tick_s, world.clock._offset_s = (
        int(ticks),
        float(tick_s),
        float(offset),
    )
    world.steps = int(state["steps"])
    world.robot.gains = np.array(state["gains"], dtype=np.float64)
    world.robot._command = [float(v) for v in state["command"]]
    world.robot._speed = [float(v) for v in state["speed"]]
    world.robot._apply()
    world.servo_rng.bit_generator.state = copy.deepcopy(state["servo_rng"])
    world.ir_noise.load_state_dict(state["ir"])
    world.line_noise.load_state_dict(state["line"])
    draws, world.line.crossing, world.line.blind, world.line.missed = state["line_miss"]
    world.line_miss_draws.load_state_dict(draws)
    world.camera_noise.load_state_dict(state["camera"])
    if "camera_flicker" in state:  # snapshots before camera profiles had no flicker
        world.camera_flicker.load_state_dict(state["camera_flicker"])
    robot.firmware.load_state_dict(state["firmware"])
    lnk = state["link"]
    link._queues = {
        way: deque((float(t), int(b)) for t, b in q) for way, q in lnk["queues"].items()
    }
    link._free_at = {way: float(v) for way, v in lnk["free_at"].items()}
    link._robot_flush_at = None if lnk["robot_flush_at"] is None else float(lnk["robot_flush_at"])
    link._dead = bool(lnk["dead"])
    link.rng.bit_generator.state = copy.deepcopy(lnk["rng"])
