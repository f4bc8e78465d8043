"""The poses and camera conditions of `bench.vision`: where the robot is placed, through
which camera, and how the detections are counted against the truth."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterator
from typing import Any

import numpy as np

from mazelab.directions import Direction
from mazelab.maze.model import INCH_M, Maze
from mazelab.vision.camera_profile import CameraProfile, load_camera_profile
from mazelab.vision.detect_disc import axle_floor_point, border_margin
from mazelab.vision.types import DISC_AHEAD_M, DISC_HEIGHT_M, Calibration, Detection
from twin.world import TwinWorld

ON_BORDER_CELLS = 0.01  # an axle this near a cell border (1.5 mm, 0.3 px) is on it
SETTLE_STEPS = 60  # physics steps after placing: the robot comes to rest on its caster


def conditions() -> dict[str, CameraProfile]:
    """The issue's conditions, each on a supersampled sensor (as a real one integrates)."""
    base = CameraProfile(supersample=2)
    r = dataclasses.replace
    return {
        "ideal (0.4.0's camera)": CameraProfile(),
        "supersampled sensor": base,
        "blur 1 px": r(base, blur_px=1.0),
        "blur 2 px": r(base, blur_px=2.0),
        "light gradient 40% + vignetting 30%": r(base, gradient=0.4, vignetting=0.3),
        "tilt 4 deg, aimed at the centre": r(
            base, tilt_deg=4, tilt_toward_deg=30, field_margin=0.1
        ).aimed_at_centre(),
        "tilt 10 deg, aimed at the centre": r(
            base, tilt_deg=10, tilt_toward_deg=120, field_margin=0.15
        ).aimed_at_centre(),
        "k1 -0.25 (barrel)": r(base, k1=-0.25),
        "k1 +0.25 (pincushion)": r(base, k1=0.25, field_margin=0.15),
        "JPEG quality 30": r(base, jpeg_quality=30),
        "320x240": r(base, width_px=320, height_px=240),
        "noise 8 gray levels": r(base, noise_counts=8.0),
        "flicker 10%": r(base, flicker=0.1),
        "webcam profile": load_camera_profile("webcam"),
        "poor profile": load_camera_profile("poor"),
    }


def refusals() -> dict[str, CameraProfile]:
    """Frames calibration must refuse: part of the maze out of view."""
    base = CameraProfile(supersample=2)
    r = dataclasses.replace
    # a webcam's flaws fade the tape where the frame cuts it (until 0.12.0 that read as a
    # bad fit: "too few pixels a cell")
    fading = r(base, blur_px=1.5, gradient=0.2, vignetting=0.15, k1=-0.1, noise_counts=3.0,
               jpeg_quality=80)  # fmt: skip
    return {
        "tilted 6 deg north, not re-aimed": r(base, tilt_deg=6, tilt_toward_deg=0),
        "moved 0.4 m south": r(base, offset_north_m=-0.4),
        "moved 0.3 m east, zoomed in": r(base, offset_east_m=0.3, field_margin=0.0),
        "moved 0.4 m east, blurred, uneven light, lens, JPEG": r(fading, offset_east_m=0.4),
        "1280x720 tilted 3 deg, not re-aimed, the same flaws": r(
            fading, width_px=1280, height_px=720, tilt_deg=3, tilt_toward_deg=200
        ),
    }


def poses(world: TwinWorld, rng: np.random.Generator, n: int) -> Iterator[tuple[Any, ...]]:
    """(frame, true cell, the axle's true floor point [cells: x east, y south], heading) of
    the robot at rest, placed up to 2.9 in from a free cell's centre where its body fits."""
    maze = world.maze
    free = [c for c in np.ndindex(maze.rows, maze.cols) if maze.is_free(c)]
    for _ in range(n):
        cell = free[int(rng.integers(len(free)))]
        offset = rng.uniform(-2.9, 2.9, 2) * INCH_M
        while not stands_clear(maze, cell, offset, world.params.body_radius_m):
            offset = rng.uniform(-2.9, 2.9, 2) * INCH_M
        heading = Direction(int(rng.integers(4)))
        world.place_robot(cell, heading, offset_m=(offset[0], offset[1]))
        for _ in range(SETTLE_STEPS):
            world.step()
        x, y, _ = world.true_pose()
        fx, fy = (
            (x + maze.width_m / 2) / maze.cell_size_m,
            (maze.height_m / 2 - y) / maze.cell_size_m,
        )
        yield world.camera_frame(), world.true_cell(), (fx, fy), heading


def stands_clear(maze: Maze, cell: Any, offset_m: np.ndarray, radius_m: float) -> bool:
    """Whether a robot of `radius_m` at `offset_m` from the cell's centre stays off every
    block and the border (a robot cannot stand inside one: the physics would push it out)."""
    x, y = np.add(maze.cell_centre_m(cell), offset_m)
    half = maze.cell_size_m / 2
    for dr, dc in np.ndindex(3, 3):
        other = (cell[0] + dr - 1, cell[1] + dc - 1)
        if maze.is_free(other):
            continue
        ox, oy = maze.cell_centre_m(other)
        gap_x, gap_y = max(abs(x - ox) - half, 0.0), max(abs(y - oy) - half, 0.0)
        if gap_x**2 + gap_y**2 < radius_m**2:
            return False
    return True


def tally(found: list[Detection], truths: list[Any]) -> tuple[int, int, int]:
    """(right, wrong, not found)."""
    right = sum(d.found and d.cell == t for d, t in zip(found, truths, strict=True))
    wrong = sum(d.found and d.cell is not None and d.cell != t
                for d, t in zip(found, truths, strict=True))  # fmt: skip
    return right, wrong, len(found) - right - wrong


def oracle_margin_right(
    found: list[Detection],
    cells: list[Any],
    floors: list[tuple[float, float]],
    headings: list[Direction],
    calibration: Calibration,
) -> tuple[int, float]:
    """(right cells, largest error [cells]) of a rule that knows the truth: trust every
    detected axle at least the detector's largest error on these poses from a cell border, a
    margin no error on them can cross (so no wrong cell), whatever the candidate's rating."""
    axles = [
        None
        if not np.isfinite(d.u)
        else axle_floor_point(
            calibration.disc_floor_point(d.u, d.v), calibration.cell_size_m, h.yaw_rad
        )
        for d, h in zip(found, headings, strict=True)
    ]
    errors = [
        max(abs(a[0] - t[0]), abs(a[1] - t[1]))
        for a, t in zip(axles, floors, strict=True)
        if a is not None
    ]
    largest = max(errors, default=0.0)
    right = sum(
        a is not None and border_margin(a) >= largest and calibration.cell_at_floor(*a) == cell
        for a, cell in zip(axles, cells, strict=True)
    )
    return right, largest


def error_sources(
    world: TwinWorld,
    calibration: Calibration,
    found: list[Detection],
    floors: list[tuple[float, float]],
    headings: list[Direction],
) -> str | None:
    """Where the error lies, in pixels against the twin camera's own projection: the
    calibration's grid (at every cell corner), and the disc's detected centre against the
    disc's point DISC_AHEAD_M ahead of the true axle and DISC_HEIGHT_M up. None for a camera
    with a lens: that projection leaves the distortion out."""
    if world.camera.profile.k1 or world.camera.profile.k2:
        return None
    maze, size = world.maze, world.maze.cell_size_m

    def on_floor(x: float, y: float, z_m: float = 0.0) -> list[float]:
        return [x * size - maze.width_m / 2, maze.height_m / 2 - y * size, z_m]

    corners = [(x, y) for x in range(maze.cols + 1) for y in range(maze.rows + 1)]
    truth = world.camera.project_to_frame(np.array([on_floor(x, y) for x, y in corners]))
    grid = np.array([calibration.to_image(x, y) for x, y in corners]) - truth
    seen = [(d, f, h) for d, f, h in zip(found, floors, headings, strict=True) if np.isfinite(d.u)]
    discs = world.camera.project_to_frame(
        np.array([
            np.add(on_floor(*f, DISC_HEIGHT_M), [DISC_AHEAD_M * math.cos(h.yaw_rad),
                                                 DISC_AHEAD_M * math.sin(h.yaw_rad), 0.0])
            for _, f, h in seen
        ])
    )  # fmt: skip
    disc = np.array([(d.u, d.v) for d, _, _ in seen]) - discs
    return (
        f"calibration's grid mean ({grid[:, 0].mean():+.3f}, {grid[:, 1].mean():+.3f}), "
        f"largest {np.abs(grid).max():.3f}; the disc's centre mean ({disc[:, 0].mean():+.3f}, "
        f"{disc[:, 1].mean():+.3f}), spread {disc.std():.3f}, largest {np.abs(disc).max():.3f} "
        f"(px; a cell is {calibration.pixels_per_cell():.1f} px)"
    )
