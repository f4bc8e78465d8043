"""Twin speed: cell moves per second, real-time factor, camera frames, a full sensor reading.
Run: python -m bench.twin [--quick]"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from bench.common import best_of, machine
from mazelab.directions import Direction
from mazelab.maze.io import load_maze
from mazelab.maze.model import INCH_M
from mazelab.vision.camera_profile import CameraProfile
from twin._pybullet import p
from twin.core_firmware import CoreFirmware
from twin.world import TwinConfig, TwinWorld

MAZE = "lab-15x15"
PLATFORM_READS = {  # the world's reads the firmware's platform layer makes, by what they read
    "ir": "read_ir",
    "line and touch": "read_line_and_touch",
    "line": "read_line_counts",
    "touch": "read_touch",
}


def moves(
    world: TwinWorld, firmware: CoreFirmware, count: int, seed: int
) -> tuple[float, float, int]:
    """(wall seconds, simulated seconds, physics steps) of `count` random moves."""
    rng = np.random.default_rng(seed)
    sim0, steps0 = world.clock.now_s, world.steps
    started = time.perf_counter()
    for _ in range(count):
        firmware.move(Direction(int(rng.integers(4))))
    return time.perf_counter() - started, world.clock.now_s - sim0, world.steps - steps0


class SensorTimer:
    """Wall time of a world's sensor reads (IR, line, touch), wrapped on the instance."""

    def __init__(self, world: TwinWorld) -> None:
        self.spent_s = dict.fromkeys(PLATFORM_READS, 0.0)
        for name, method in PLATFORM_READS.items():
            setattr(world, method, self._timed(name, getattr(world, method)))

    def _timed(self, name: str, read: Callable[[], Any]) -> Callable[[], Any]:
        def timed() -> Any:
            started = time.perf_counter()
            try:
                return read()
            finally:
                self.spent_s[name] += time.perf_counter() - started

        return timed


def tick_budget(world: TwinWorld, sensors: SensorTimer, wall_s: float, steps: int) -> None:
    """Where a control tick's wall time went, against a bare step at rest and turning."""
    client = world.client
    bare = {}
    for label, command in (("at rest", 0.0), ("turning", world.params.firmware.turn_command)):
        world.robot.set_commands(command, -command)
        for _ in range(20):
            world.step()
        chunk_s, _ = best_of(
            3, lambda: [p.stepSimulation(physicsClientId=client) for _ in range(1000)]
        )
        bare[label] = 1e3 * chunk_s  # µs a call
    world.robot.stop_now()
    tick, physics = 1e6 * wall_s / steps, 1e6 * world.physics_wall_s / steps
    read = {name: 1e6 * s / steps for name, s in sensors.spent_s.items()}
    rest = tick - physics - sum(read.values())
    touch = world.touch
    print(
        f"  a tick: {tick:.1f} µs = physics {physics:.1f} (a bare call {bare['at rest']:.1f} "
        f"at rest, {bare['turning']:.1f} turning) + sensors IR {read['ir']:.1f}, line and "
        f"touch {read['line and touch']:.1f}, line {read['line']:.1f}, touch "
        f"{read['touch']:.1f} + firmware core and platform layer {rest:.1f}; "
        f"x{tick / bare['at rest']:.2f} of a bare call at rest, its physics alone "
        f"x{physics / bare['at rest']:.2f} (the run's target, x1.3, also holds the camera and "
        "the host)"
    )
    print(
        f"  touch reads {touch.reads}, of which {touch.reads - touch.contact_queries} "
        f"({1 - touch.contact_queries / max(touch.reads, 1):.0%}) answered from the clearance "
        "map without asking PyBullet for contacts"
    )


def camera_figures(width: int, height: int, frames: int) -> None:
    """Composited frame (with noise) against a full render, same process, same scene."""
    camera = CameraProfile(width_px=width, height_px=height)
    world = TwinWorld(load_maze(MAZE), TwinConfig(seed=0, camera=camera))
    rng = np.random.default_rng(1)
    cells = [(int(rng.integers(15)), int(rng.integers(15))) for _ in range(frames)]
    free = [c for c in cells if world.maze.is_free(c)]
    full_s, composite_s, differing = 0.0, 0.0, []
    for cell in free:
        world.place_robot(
            cell, Direction(int(rng.integers(4))), offset_m=tuple(rng.uniform(-1, 1, 2) * INCH_M)
        )
        t0 = time.perf_counter()
        full = world.camera.render_full()
        t1 = time.perf_counter()
        frame = world.camera_frame()
        t2 = time.perf_counter()
        full_s += t1 - t0
        composite_s += t2 - t1
        x, y, _ = world.true_pose()
        window = world.camera.robot_window(
            x, y, world.params.body_radius_m + 0.006, world.params.height_m
        )
        differing.append(int(np.count_nonzero(world.camera.clean_frame(window) != full)))
        del frame
    n = len(free)
    full_ms, frame_ms = 1e3 * full_s / n, 1e3 * composite_s / n
    print(
        f"camera {width}x{height}: full render {full_ms:6.2f} ms, composited frame with noise "
        f"{frame_ms:6.2f} ms (x{full_ms / frame_ms:.1f} faster); pixels differing from the "
        f"full render over {n} poses: max {max(differing)}, mean {np.mean(differing):.2f}"
    )
    world.close()


def main() -> None:
    """Print every figure; the baselines run in this process."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    count = 100 if args.quick else 400
    print(f"machine: {machine()}")
    world = TwinWorld(load_maze(MAZE), TwinConfig(seed=0))
    firmware = CoreFirmware(world, np.random.default_rng(0))
    sensors = SensorTimer(world)  # its wrapper's own cost lands in the platform layer's share
    wall, sim, steps = moves(world, firmware, count, seed=0)
    print(
        f"{MAZE}, {count} random moves, all sensors, default noise: {count / wall:6.1f} moves/s, "
        f"real-time factor {sim / wall:5.0f}x, {steps / count:.0f} physics steps per move, "
        f"{1e6 * wall / steps:.1f} µs per control tick (targets: >= 100 moves/s, >= 100x)"
    )
    tick_budget(world, sensors, wall, steps)
    client = world.client
    step_s, _ = best_of(3, lambda: [p.stepSimulation(physicsClientId=client) for _ in range(1000)])
    per_move_ms = step_s * steps / count
    print(
        f"  of which a bare stepSimulation: {1e3 * step_s:.1f} µs ({per_move_ms:.2f} ms per move)"
    )
    sense_s, _ = best_of(3, lambda: [firmware.sense() for _ in range(500)])
    ir_s, _ = best_of(3, lambda: [world.read_ir() for _ in range(500)])
    line_s, _ = best_of(3, lambda: [world.read_line() for _ in range(500)])
    touch_s, _ = best_of(3, lambda: [world.read_touch() for _ in range(500)])
    print(
        f"one full sensor reading: {2e3 * sense_s:.0f} µs (IR {4 * 9} rays {2e3 * ir_s:.0f} µs, "
        f"line {2e3 * line_s:.0f} µs, touch {2e3 * touch_s:.0f} µs)"
    )
    world.close()
    frames = 20 if args.quick else 60
    camera_figures(512, 480, frames)
    camera_figures(256, 240, frames)
    print("target: a 512x480 frame in <= 30 ms")


if __name__ == "__main__":
    main()
