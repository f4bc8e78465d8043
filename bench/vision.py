"""Vision speed and accuracy on twin frames, next to the paper's 0.10 s per image.
Run: python -m bench.vision [--quick]"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np

from bench.common import machine
from mazelab.directions import Direction
from mazelab.maze.io import load_maze
from mazelab.maze.model import INCH_M
from mazelab.vision.calibrate import calibrate_for_maze
from mazelab.vision.detect_blob import detect_blob
from mazelab.vision.detect_paper import detect_paper
from mazelab.vision.track import TrackingDetector
from mazelab.vision.types import Calibration, Detection
from twin.world import TwinConfig, TwinWorld

PAPER_S_PER_IMAGE = 0.10


def main() -> None:
    """Time calibration and both detectors; count right cells on random poses."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    poses = 100 if args.quick else 500
    print(f"machine: {machine()}")
    maze = load_maze("lab-15x15")
    world = TwinWorld(maze, TwinConfig(seed=2))
    first = world.camera_frame()
    started = time.perf_counter()
    repeats = 10
    for _ in range(repeats):
        calibration = calibrate_for_maze(first, maze)
    calibrate_ms = 1e3 * (time.perf_counter() - started) / repeats
    rng = np.random.default_rng(7)
    free = [c for c in np.ndindex(maze.rows, maze.cols) if maze.is_free(c)]
    frames, truths, margins = [], [], []
    for _ in range(poses):
        cell = free[int(rng.integers(len(free)))]
        offset = rng.uniform(-2.9, 2.9, 2) * INCH_M
        world.place_robot(cell, Direction(int(rng.integers(4))), offset_m=(offset[0], offset[1]))
        x, y, _ = world.true_pose()
        truth = world.true_cell()
        assert truth is not None
        cx, cy = maze.cell_centre_m(truth)
        margins.append(maze.cell_size_m / 2 - max(abs(x - cx), abs(y - cy)))
        truths.append(truth)
        frames.append(world.camera_frame())
    walk = _walk_frames(world, rng, poses)
    world.close()
    print(
        f"calibration from one 512x480 frame: {calibrate_ms:.1f} ms, {calibration.points} crossings"
    )
    for name, detect in (("paper scan", detect_paper), ("robust blob", detect_blob)):
        started = time.perf_counter()
        found = [detect(frame, calibration) for frame in frames]
        ms = 1e3 * (time.perf_counter() - started) / len(frames)
        far = [d.cell == t for d, t, m in zip(found, truths, margins, strict=True) if m >= INCH_M]
        near = [d.cell == t for d, t, m in zip(found, truths, margins, strict=True) if m < INCH_M]
        speedup = 1e3 * PAPER_S_PER_IMAGE / ms
        print(
            f"{name:12s}: {ms:6.3f} ms a frame (x{speedup:,.0f} faster than the "
            f"paper's 0.10 s); right cell {sum(far)}/{len(far)} at >= 1 in from a border, "
            f"{sum(near)}/{len(near)} nearer"
        )
    print("targets: robust <= 1 ms, paper scan <= 2 ms, both 100% at >= 1 in from a border")
    tracker = TrackingDetector()
    walk_frames, walk_truths = zip(*walk, strict=True)
    detectors: dict[str, Callable[[np.ndarray, Calibration], Detection]] = {
        "blob, whole grid": detect_blob,
        "blob, tracking": tracker,
    }
    for name, detector in detectors.items():
        started = time.perf_counter()
        found = [detector(frame, calibration) for frame in walk_frames]
        ms = 1e3 * (time.perf_counter() - started) / len(walk_frames)
        right = sum(d.cell == t for d, t in zip(found, walk_truths, strict=True))
        print(f"{name:16s} on a {len(walk_frames)}-move walk: {ms:.3f} ms a frame, right "
              f"{right}/{len(walk_frames)}")  # fmt: skip
    print(f"tracking fell back to the whole grid {tracker.full_searches} time(s)")


def _walk_frames(
    world: TwinWorld, rng: np.random.Generator, moves: int
) -> list[tuple[np.ndarray, tuple[int, int]]]:
    """Frames of a random walk of one-cell moves (as the loop sees them), centred poses."""
    maze = world.maze
    cell, out = maze.start, []
    for _ in range(moves):
        options = [d.step(cell) for d in Direction if maze.is_free(d.step(cell))]
        cell = options[int(rng.integers(len(options)))]
        world.place_robot(cell, Direction.N)
        out.append((world.camera_frame(), cell))
    return out


if __name__ == "__main__":
    main()
