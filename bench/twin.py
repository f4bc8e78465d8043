"""Twin speed: cell moves per second, real-time factor, camera frames, a full sensor reading.
Run: python -m bench.twin [--quick]"""

from __future__ import annotations

import argparse
import time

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
    wall, sim, steps = moves(world, firmware, count, seed=0)
    print(
        f"{MAZE}, {count} random moves, all sensors, default noise: {count / wall:6.1f} moves/s, "
        f"real-time factor {sim / wall:5.0f}x, {steps / count:.0f} physics steps per move, "
        f"{1e6 * wall / steps:.1f} µs per control tick (targets: >= 100 moves/s, >= 100x)"
    )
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
