"""Save and restore a twin robot exactly: physics (a .bullet file), clocks, noise streams,
firmware, protocol server and link, so that a resumed run continues bit for bit."""

from __future__ import annotations

import copy
from collections import deque
from pathlib import Path
from typing import Any

import numpy as np

from mazelab.directions import Direction
from twin._pybullet import p
from twin.link_factory import TwinRobot


def _cache_state(cache: tuple[tuple[int, int, bytes], bytes] | None) -> dict[str, Any] | None:
    if cache is None:
        return None
    (seq, kind, payload), reply = cache
    return {"key": [seq, kind, list(payload)], "reply": list(reply)}


def snapshot(robot: TwinRobot, bullet_path: Path) -> dict[str, Any]:
    """Write the physics to `bullet_path` and return everything else as JSON-ready data.

    Call between commands: the robot must be idle (no move in progress).
    """
    world, server, link = robot.world, robot.server, robot.link
    if server.busy:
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
        "firmware": {
            "heading": int(robot.firmware.heading),
            "counters": vars(robot.firmware.counters).copy(),
            "turn_carry": [robot.firmware._turn_carry[1], robot.firmware._turn_carry[2]],
        },
        "server": {
            "boot_id": server.boot_id,
            "greeted": server.greeted,
            "cache": _cache_state(server._cache),
            "last_command_id": server.last_command_id,
            "executed_moves": server.executed_moves,
            "move_log": list(server.move_log),
            "parser": server.parser.state_dict(),
            "rng": copy.deepcopy(server.rng.bit_generator.state),
        },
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
    world, server, link = robot.world, robot.server, robot.link
    p.restoreState(fileName=str(bullet_path), physicsClientId=world.client)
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
    robot.firmware.heading = Direction(state["firmware"]["heading"])
    carry = state["firmware"]["turn_carry"]
    robot.firmware._turn_carry = {1: float(carry[0]), 2: float(carry[1])}
    for key, value in state["firmware"]["counters"].items():
        setattr(robot.firmware.counters, key, int(value))
    srv = state["server"]
    server.boot_id = int(srv["boot_id"])
    server.greeted = bool(srv["greeted"])
    cache = srv["cache"]
    server._cache = None
    if cache is not None:
        key = (int(cache["key"][0]), int(cache["key"][1]), bytes(cache["key"][2]))
        server._cache = (key, bytes(cache["reply"]))
    server.last_command_id = int(srv["last_command_id"])
    server.executed_moves = int(srv["executed_moves"])
    server.move_log = [int(v) for v in srv["move_log"]]
    server.parser.load_state_dict(srv["parser"])
    server.rng.bit_generator.state = copy.deepcopy(srv["rng"])
    lnk = state["link"]
    link._queues = {
        way: deque((float(t), int(b)) for t, b in q) for way, q in lnk["queues"].items()
    }
    link._free_at = {way: float(v) for way, v in lnk["free_at"].items()}
    link._robot_flush_at = None if lnk["robot_flush_at"] is None else float(lnk["robot_flush_at"])
    link._dead = bool(lnk["dead"])
    link.rng.bit_generator.state = copy.deepcopy(lnk["rng"])
