"""The firmware's motion primitives on the physics: 200 random moves, determinism."""

from __future__ import annotations

import numpy as np
import pytest

from mazelab.directions import Direction
from mazelab.link.results import MoveOutcome
from mazelab.maze.graph import move
from mazelab.maze.io import load_maze
from twin.core_firmware import CoreFirmware
from twin.world import TwinConfig, TwinWorld


def random_moves(noise_scale: float, seed: int, moves: int = 200) -> tuple[int, dict[str, int]]:
    """Wrong cells after `moves` random moves (the robot is put back after each miss)."""
    maze = load_maze("lab-15x15")
    world = TwinWorld(maze, TwinConfig(seed=seed, noise_scale=noise_scale))
    firmware = CoreFirmware(world, np.random.default_rng(0))
    rng = np.random.default_rng(seed)
    cell, wrong, outcomes = maze.start, 0, {o.name: 0 for o in MoveOutcome}
    try:
        for _ in range(moves):
            direction = Direction(int(rng.integers(4)))
            result = firmware.move(direction)
            outcomes[result.outcome.name] += 1
            intended, _ = move(maze, cell, direction)
            if world.true_cell() != intended:
                wrong += 1
                world.place_robot(intended, firmware.heading)
            cell = intended
    finally:
        world.close()
    return wrong, outcomes


@pytest.mark.slow
def test_noise_free_moves_always_end_in_the_intended_cell() -> None:
    wrong, outcomes = random_moves(noise_scale=0.0, seed=1)
    assert wrong == 0, f"{wrong} of 200 noise-free moves ended in the wrong cell ({outcomes})"
    assert outcomes["BLOCKED"] > 20, "the walk should probe obstacles and borders too"


@pytest.mark.slow
def test_default_noise_moves_end_in_the_intended_cell() -> None:
    """With the default noise (servos trimmed to 0.5 %) every move still ends in its cell:
    the docs' 0 wrong in 1,200 (seeds 2-7); the test walks seeds 2 and 3."""
    wrong = sum(random_moves(noise_scale=1.0, seed=s)[0] for s in (2, 3))
    assert wrong == 0, f"{wrong} of 400 moves ended in the wrong cell"


@pytest.mark.slow
def test_same_seed_same_poses_bit_for_bit() -> None:
    maze = load_maze("lab-15x15")

    def poses(seed: int) -> list[tuple[float, float, float]]:
        world = TwinWorld(maze, TwinConfig(seed=seed))
        firmware = CoreFirmware(world, np.random.default_rng(0))
        rng = np.random.default_rng(0)
        out = []
        try:
            for _ in range(100):
                firmware.move(Direction(int(rng.integers(4))))
                out.append(world.true_pose())
        finally:
            world.close()
        return out

    first, second = poses(5), poses(5)
    assert first == second, "same seed gave different poses"
    assert poses(6) != first, "a different seed should change the noise"


def test_blocked_move_turns_but_does_not_drive() -> None:
    maze = load_maze("lab-6x6-6")
    world = TwinWorld(maze, TwinConfig(seed=0, noise_scale=0.0))
    firmware = CoreFirmware(world, np.random.default_rng(0))
    try:
        result = firmware.move(Direction.W)  # the west border
        assert result.outcome is MoveOutcome.BLOCKED
        assert world.true_cell() == maze.start
        assert firmware.heading is Direction.W
        assert result.readings.blocked()[Direction.W]
    finally:
        world.close()


def test_a_robot_that_never_sees_the_tape_stops_at_the_to_line_limit() -> None:
    """Every crossing unseen (line miss 1): the core's to-line limit stops the motors."""
    maze = load_maze("lab-6x6-6")
    world = TwinWorld(maze, TwinConfig(seed=0, noise_scale=0.0, line_miss=1.0))
    firmware = CoreFirmware(world, np.random.default_rng(0))
    limit_s = world.params.firmware.to_line_limit_s
    try:
        result = firmware.move(Direction.N)
        assert result.outcome is MoveOutcome.TIMEOUT
        assert limit_s < result.duration_s <= limit_s + 0.05, result.duration_s
        assert world.robot._command == [0.0, 0.0], "motors must be off after the timeout"
    finally:
        world.close()


def test_a_snapshot_keeps_the_trim_and_one_from_before_the_trim_loads_with_none() -> None:
    """The core's snapshot carries the trim; 0.18.0's snapshot, without the squaring side,
    turn flag and trim (and the 9 ints ALIGN added after them in 0.26.0, and the 103 of its
    kept readings and sector fit in 0.29.0, and in 0.30.0 the 12 of the fit's sector sums and
    the 6 of the control periods' timing), loads with the trim at 0 and the rest as saved."""
    maze = load_maze("lab-15x15")
    world = TwinWorld(maze, TwinConfig(seed=1, drift=0.03))
    firmware = CoreFirmware(world, np.random.default_rng(0))
    try:
        for _ in range(6):  # back and forth: straight moves that learn the trim
            for way in (Direction.N, Direction.S):
                firmware.move(way)
        trim = firmware.trim_per_mille
        assert trim > 0, f"3% drift (left faster) should trim the left servo: {trim}"
        state = firmware.state_dict()
        fresh = CoreFirmware(world, np.random.default_rng(0))
        fresh.load_state_dict(state)
        assert fresh.trim_per_mille == trim, "the snapshot lost the trim"
        since_0_18 = 3 + 9 + 103 + 12 + 6
        older = dict(state, core=state["core"][:-since_0_18])
        fresh.load_state_dict(older)
        assert fresh.trim_per_mille == 0, "a snapshot without the trim must load with none"
        loaded = fresh.state_dict()["core"]
        assert loaded[:-since_0_18] == older["core"], "the rest must load as saved"
    finally:
        world.close()


def test_a_reboot_keeps_the_trim_and_a_new_robot_starts_without() -> None:
    """The servos' difference outlives a power cycle, and the Handy Board keeps the trim in
    persistent memory: after a reboot (a new boot id, no greeting) the trim is the one
    learned; a robot just loaded (a new CoreFirmware) has none."""
    maze = load_maze("lab-15x15")
    world = TwinWorld(maze, TwinConfig(seed=1, drift=0.03))
    firmware = CoreFirmware(world, np.random.default_rng(0))
    try:
        for _ in range(6):
            for way in (Direction.N, Direction.S):
                firmware.move(way)
        trim, boot_id = firmware.trim_per_mille, firmware.boot_id
        assert trim > 0, f"3% drift (left faster) should trim the left servo: {trim}"
        firmware.reboot()
        assert firmware.boot_id != boot_id, "the reboot drew no new boot id"
        assert firmware.trim_per_mille == trim, "the reboot lost the trim"
        assert CoreFirmware(world, np.random.default_rng(0)).trim_per_mille == 0, (
            "a robot just loaded should start without a trim"
        )
    finally:
        world.close()
