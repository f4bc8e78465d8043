"""`mazelab vision check`: calibrate from the image, find the robot, write an annotated PNG."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from mazelab.cli.lists import (
    add_camera_profile_option,
    add_maze_option,
    check_backend_options,
    maze_of,
    positive_int,
    seed_int,
)
from mazelab.errors import ConfigError
from mazelab.interface.backends import lab_camera, twin_camera, twin_world
from mazelab.runs.folder import fresh_folder


def register(sub: Any) -> None:
    """Add `vision check`."""
    vision = sub.add_parser("vision", help="the overhead camera")
    actions = vision.add_subparsers(dest="action", required=True, parser_class=type(vision))
    check = actions.add_parser("check", help="calibrate, detect the robot, write an annotated PNG")
    check.add_argument(
        "--backend", choices=["twin", "real"], default="twin",
        help="the twin's camera or the lab's (%(default)s)",
    )  # fmt: skip
    add_maze_option(check, "lab-15x15")
    check.add_argument(
        "--camera", default="0",
        help="real: device index, stream URL, snapshot:URL, video or image file (%(default)s)",
    )  # fmt: skip
    add_camera_profile_option(check)
    check.add_argument(
        "--frames", type=positive_int, default=1,
        help="calibrate on the median of this many frames (%(default)s)",
    )  # fmt: skip
    check.add_argument("--seed", type=seed_int, default=0, help="twin: its seed (%(default)s)")
    check.add_argument(
        "--out", type=Path, default=None,
        help="a new or empty folder for vision-check.png (default: runs/<time>-vision-check)",
    )  # fmt: skip
    check.set_defaults(handler=_check, default_of=check.get_default)


def _check(args: argparse.Namespace) -> int:
    from mazelab.vision.annotate import annotate, captioned, write_image
    from mazelab.vision.detect_blob import detect_blob
    from mazelab.vision.detect_paper import detect_paper
    from mazelab.vision.locator import RobotLocator
    from mazelab.vision.types import AS_MAPPED

    check_backend_options(args, args.default_of, ("camera_profile", "seed"), ("camera",))
    maze = maze_of(args)
    out = fresh_folder(args.out, Path("runs"), "vision-check")  # never over an earlier check
    camera: Any
    if args.backend == "twin":
        world = twin_world(maze, args.seed, args.camera_profile)
        camera = twin_camera(world)
    else:
        camera = lab_camera(args.camera)
    try:
        frames = [camera.grab() for _ in range(args.frames)]
    finally:
        camera.close()
    locator = RobotLocator.for_maze(maze)
    calibration = locator.calibrate(frames)
    frame = frames[-1]
    detections = {
        "disc": locator.locate(frame),
        "blob": detect_blob(frame, calibration),
        "paper": detect_paper(frame, calibration),
    }
    out.mkdir(parents=True, exist_ok=True)
    path = out / "vision-check.png"
    write_image(path, captioned(annotate(frame, calibration, detections), detections))
    lens = calibration.lens
    nadir = calibration.camera_floor_xy
    print(
        f"calibration: {calibration.points} tape crossings, rms {calibration.rms_px:.2f} px, "
        f"{calibration.pixels_per_cell():.1f} px a cell, lens k1 {lens.k1:+.3f} k2 {lens.k2:+.3f}"
        + ("" if calibration.lines_on_tape is None else
           f", inner lines on the tape {100 * calibration.lines_on_tape:.0f}%")
        + ("" if calibration.inner_fit_gap_cells is None else
           f", the inner crossings' own fit within {calibration.inner_fit_gap_cells:.3f} cells")
        + ("" if nadir is None else f", camera above floor point ({nadir[0]:.2f}, {nadir[1]:.2f}) "
           "cells from the north-west corner (x east, y south)")
        + ("" if calibration.seen_as == AS_MAPPED else
           f"; the frame shows the maze {calibration.seen_as}")
    )  # fmt: skip
    for name, det in detections.items():
        where = f"cell {det.cell} at ({det.u:.1f}, {det.v:.1f}) px, confidence {det.confidence:.2f}"
        best = det.confidence
        untrusted = "" if best <= 0 else f" (the best candidate's confidence {best:.2f})"
        print(f"{name:5s} detector: {where if det.found else 'no robot found' + untrusted}")
    if args.backend == "twin":
        print(f"true cell: {world.true_cell()}")
        world.close()
    print(f"wrote {path}")
    if not any(d.found for d in detections.values()):
        raise ConfigError(
            "--camera", f"no detector found the robot in the frame (what it saw: {path})"
        )
    return 0
