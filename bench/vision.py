"""Vision under a lab camera's flaws, on twin frames: right, wrong and not-found cells per
camera condition for the earlier pipeline (0.4.0's calibration and blob detector, loaded from
git in this process) and today's (lens-aware calibration, the disc detector); calibration's
refusals; detection and calibration times; a picture per camera profile.
Run: python -m bench.vision [--quick] [--poses N] [--pictures DIR]"""

from __future__ import annotations

import argparse
import importlib.util
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

from bench.common import machine
from bench.vision_poses import (
    ON_BORDER_CELLS,
    conditions,
    error_sources,
    oracle_margin_right,
    poses,
    refusals,
    tally,
)
from mazelab.directions import Direction
from mazelab.maze.io import load_maze
from mazelab.maze.model import Maze
from mazelab.vision.annotate import annotate, captioned, write_image
from mazelab.vision.calibrate import blocked_cells, calibrate, calibrate_for_maze
from mazelab.vision.camera_profile import CameraProfile, load_camera_profile
from mazelab.vision.detect_blob import detect_blob
from mazelab.vision.detect_disc import border_margin, detect_disc
from mazelab.vision.grid_view import CalibrationError
from mazelab.vision.track import TrackingDetector
from mazelab.vision.types import Calibration, Detection
from twin._pybullet import p
from twin.world import TwinConfig, TwinWorld

BASELINE_COMMIT = "f27724c"  # the last commit with 0.4.0's calibration
TIMING_PASSES = 3  # the machine is noisy: the best pass of a few
COLD_STEPS = 60  # bare physics steps before each look of the cold-cache timing
Detector = Callable[[np.ndarray, Calibration], Detection]


def baseline_calibrate() -> Callable[[np.ndarray, Maze], Calibration] | None:
    """0.4.0's calibrate_for_maze, from git (None when the history is not there)."""
    for revision in (BASELINE_COMMIT,):
        try:
            source = subprocess.run(
                ["git", "show", f"{revision}:mazelab/vision/calibrate.py"],
                capture_output=True, text=True, check=True,
            ).stdout  # fmt: skip
        except (OSError, subprocess.CalledProcessError):
            continue
        spec = importlib.util.spec_from_loader("baseline_calibrate", loader=None)
        assert spec is not None
        module: ModuleType = importlib.util.module_from_spec(spec)
        sys.modules["baseline_calibrate"] = module
        exec(compile(source, f"{revision}:calibrate.py", "exec"), module.__dict__)
        return module.calibrate_for_maze  # type: ignore[no-any-return]
    return None


def calibrate_or_say(
    calibrate: Callable[[np.ndarray, Maze], Calibration], frame: np.ndarray, maze: Maze
) -> Calibration | str:
    """A calibration, or why there is none (one line)."""
    try:
        return calibrate(frame, maze)
    except CalibrationError as exc:
        return str(exc)
    except Exception as exc:  # the baseline's own failures are reported, not raised
        return f"{type(exc).__name__}: {exc}"


def run_condition(
    name: str, profile: CameraProfile, maze: Maze, n: int, before: Any, pictures: Path | None
) -> None:
    """One row of the table."""
    world = TwinWorld(maze, TwinConfig(seed=2, camera=profile))
    first = world.camera_frame()
    started = time.perf_counter()
    after_cal = calibrate_or_say(calibrate_for_maze, first, maze)
    calibrate_s = time.perf_counter() - started
    before_cal = calibrate_or_say(before, first, maze) if before is not None else "no baseline"
    frames, truths, floors, headings = [], [], [], []
    for frame, truth, floor, heading in poses(world, np.random.default_rng(7), n):
        frames.append(frame)
        truths.append(truth)
        floors.append(floor)
        headings.append(heading)
    margins = [border_margin(floor) for floor in floors]
    near = [m < ON_BORDER_CELLS for m in margins]
    cells = {}
    for label, cal, detect in (
        ("before", before_cal, detect_blob),
        ("after, no heading", after_cal, detect_disc),
        ("after", after_cal, detect_disc),
    ):
        if isinstance(cal, str):
            cells[label] = f"calibration failed: {cal[:70]}"
            continue
        if label == "after":
            found = [
                detect_disc(f, cal, heading_rad=h.yaw_rad)
                for f, h in zip(frames, headings, strict=True)
            ]
        else:
            found = [detect(f, cal) for f in frames]
        r, w, m = tally(found, truths)
        nr, nw, nm = tally(
            [d for d, c in zip(found, near, strict=True) if c],
            [t for t, c in zip(truths, near, strict=True) if c],
        )
        text = f"right {r}/{len(found)} ({100 * r / len(found):.1f}%), wrong {w}, not found {m}"
        text += f"; of them {sum(near)} on a border: {nr} right, {nw} wrong, {nm} not found"
        if label == "after":
            text += f"; calibration {calibrate_s:.2f} s, lens k1 {cal.lens.k1:+.3f}"
            bound, largest = oracle_margin_right(found, truths, floors, headings, cal)
            text += (
                f"; trusting every axle at least the largest error ({largest:.4f} cells) "
                f"from a border: right {bound} ({100 * bound / len(found):.1f}%)"
            )
            sources = error_sources(world, cal, found, floors, headings)
            if sources is not None:
                text += f"; where the error lies: {sources}"
        cells[label] = text
    world.close()
    lines = [f"  {label}: {text}" for label, text in cells.items()]
    print(f"{name}:", *lines, sep="\n", flush=True)
    pictured = name.endswith("profile") or name.startswith("ideal")
    if pictures is not None and pictured and not isinstance(after_cal, str):
        seen = {"disc": detect_disc(frames[0], after_cal)}
        picture = captioned(annotate(frames[0], after_cal, seen), seen)
        write_image(pictures / f"camera-{name.split(maxsplit=1)[0]}.png", picture)


TURNS: dict[str, Callable[[np.ndarray], np.ndarray]] = {  # a camera mounted turned, or a
    # webcam that mirrors: the frame so changed
    "turned 90 deg clockwise": lambda f: np.rot90(f, -1),
    "turned 180 deg": lambda f: np.rot90(f, 2),
    "turned 90 deg counter-clockwise": lambda f: np.rot90(f, 1),
    "mirrored left to right": lambda f: f[:, ::-1],
    "mirrored top to bottom": lambda f: f[::-1, :],
    "mirrored, turned 90 deg": lambda f: np.rot90(f, 1)[:, ::-1],
}
QUARTER_TURNS = {  # the mounts that show a maze that is not square as cols x rows cells
    "turned 90 deg clockwise": TURNS["turned 90 deg clockwise"],
    "turned 90 deg counter-clockwise": TURNS["turned 90 deg counter-clockwise"],
    "mirrored, turned 90 deg": TURNS["mirrored, turned 90 deg"],
    "flipped, turned 90 deg": lambda f: np.rot90(f, 1)[::-1, :],
}


def turned_mounts(
    maze: Maze, n: int, mounts: dict[str, Callable[[np.ndarray], np.ndarray]] = TURNS
) -> None:
    """Right / wrong / not found over `n` poses through a camera mounted each way, the grid
    taken as mapped (0.11.1: calibration without the maze's cubes) and as the cubes say."""
    world = TwinWorld(maze, TwinConfig(seed=2, camera=load_camera_profile("webcam")))
    first = world.camera_frame()
    posed = list(poses(world, np.random.default_rng(11), n))
    world.close()
    print(f"turned and mirrored mounts, {maze.name} (webcam profile, {n} poses each, given the "
          "heading):")  # fmt: skip
    for name, turn in mounts.items():
        seen = np.ascontiguousarray(turn(first))
        row = []
        for label, cubes in (("as mapped", None), ("from the cubes", blocked_cells(maze))):
            try:
                cal = calibrate(seen, maze.rows, maze.cols, maze.cell_size_m, blocked=cubes)
            except CalibrationError as exc:
                row.append(f"{label}: refused ({str(exc)[:60]}...)")
                continue
            found = [
                detect_disc(np.ascontiguousarray(turn(f)), cal, heading_rad=h.yaw_rad)
                for f, _, _, h in posed
            ]
            r, w, m = tally(found, [truth for _, truth, _, _ in posed])
            row.append(f"{label}: right {r}, wrong {w}, not found {m}")
        print(f"  {name}: " + "; ".join(row))


def timings(maze: Maze) -> None:
    """Detection and calibration times at 512x480 on the ideal camera, hot loops."""
    world = TwinWorld(maze, TwinConfig(seed=2))
    first = world.camera_frame()
    started = time.perf_counter()
    calibration = calibrate_for_maze(first, maze)
    calibrate_ms = 1e3 * (time.perf_counter() - started)
    rng = np.random.default_rng(3)
    walk = []
    cell = maze.start
    for _ in range(200):
        options = [d.step(cell) for d in Direction if maze.is_free(d.step(cell))]
        cell = options[int(rng.integers(len(options)))]
        world.place_robot(cell, Direction.N)
        walk.append(world.camera_frame())
    rows: dict[str, Detector] = {
        "disc, whole grid": detect_disc,
        "disc, tracking": TrackingDetector(),
        "blob (0.4.0), whole grid": detect_blob,
        "blob (0.4.0), tracking": TrackingDetector(detect=detect_blob),
    }
    print(f"calibration (ideal camera, 512x480): {calibrate_ms:.0f} ms")
    for name, detector in rows.items():
        passes = []
        for _ in range(TIMING_PASSES):
            for frame in walk[:5]:
                detector(frame, calibration)
            started = time.perf_counter()
            for frame in walk:
                detector(frame, calibration)
            passes.append(1e3 * (time.perf_counter() - started) / len(walk))
        print(f"{name:26s}: {min(passes):.2f} ms a frame over a {len(walk)}-move walk "
              f"(best of {TIMING_PASSES}; worst {max(passes):.2f})")  # fmt: skip
    cold = cold_tracking_ms(world, walk, calibration)
    world.close()
    print(f"disc, tracking, {COLD_STEPS} physics steps before each look (caches cold, as in a "
          f"run): {cold:.2f} ms a frame (median over {TIMING_PASSES} walks)")  # fmt: skip
    print("targets: tracking <= 1 ms, whole grid <= 3 ms")


def cold_tracking_ms(world: TwinWorld, walk: list[np.ndarray], calibration: Calibration) -> float:
    """The tracking detector's median time a frame [ms] with COLD_STEPS bare physics steps
    before each look: the physics evicts the detector's code and data, as between a run's
    looks."""
    tracker, times = TrackingDetector(), []
    for _ in range(TIMING_PASSES):
        for frame in walk:
            for _ in range(COLD_STEPS):
                p.stepSimulation(physicsClientId=world.client)
            started = time.perf_counter()
            tracker(frame, calibration)
            times.append(time.perf_counter() - started)
    return 1e3 * float(np.median(times))


def main() -> None:
    """Print the table, the refusals and the times."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="100 poses per condition")
    parser.add_argument("--poses", type=int, default=None)
    parser.add_argument("--only", help="conditions whose name contains this")
    parser.add_argument("--pictures", type=Path, default=None, help="write camera-*.png here")
    args = parser.parse_args()
    n = args.poses or (100 if args.quick else 500)
    maze = load_maze("lab-15x15")
    print(f"machine: {machine()}")
    print(
        f"{n} random poses at rest per condition on lab-15x15 (offsets up to 2.9 in from a "
        "centre where the body fits, any heading); 'on a border': the axle under "
        f"{ON_BORDER_CELLS} cells from one; 'after' is given the heading, as the loop knows it"
    )
    before = baseline_calibrate()
    if args.pictures is not None:
        args.pictures.mkdir(parents=True, exist_ok=True)
    for name, profile in conditions().items():
        if args.only is None or args.only in name:
            run_condition(name, profile, maze, n, before, args.pictures)
    print("refusals (part of the maze out of view):")
    for name, profile in refusals().items():
        world = TwinWorld(maze, TwinConfig(seed=2, camera=profile))
        frame = world.camera_frame()
        world.close()
        after = calibrate_or_say(calibrate_for_maze, frame, maze)
        old = calibrate_or_say(before, frame, maze) if before is not None else "no baseline"
        said = after if isinstance(after, str) else "NOT REFUSED"
        was = old if isinstance(old, str) else f"fitted a grid ({old.points} crossings)"
        print(f"  {name}:\n    before: {was}\n    after:  {said}")
    blank = calibrate_or_say(calibrate_for_maze, np.full((480, 512), 40, np.uint8), maze)
    print(f"  a frame with no maze: {blank}")
    turned_mounts(maze, min(n, 100))
    turned_mounts(load_maze("dyna-18x12"), min(n, 100), QUARTER_TURNS)
    timings(maze)


if __name__ == "__main__":
    main()
