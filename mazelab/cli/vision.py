"""`mazelab vision check`: calibrate from the image, find the robot, write an annotated PNG."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from mazelab.errors import ConfigError
from mazelab.interface.backends import lab_camera, twin_camera, twin_world
from mazelab.maze.io import load_maze


def register(sub: Any) -> None:
    """Add `vision check`."""
    vision = sub.add_parser("vision", help="the overhead camera")
    actions = vision.add_subparsers(dest="action", required=True, parser_class=type(vision))
    check = actions.add_parser("check", help="calibrate, detect the robot, write an annotated PNG")
    check.add_argument("--backend", choices=["twin", "real"], default="twin")
    check.add_argument("--maze", default="lab-15x15")
    check.add_argument(
        "--camera", default="0", help="real backend: device index, URL or video file"
    )
    check.add_argument("--seed", type=int, default=0)
    check.add_argument("--out", type=Path, default=Path("runs/vision-check"))
    check.set_defaults(handler=_check)


def _check(args: argparse.Namespace) -> int:
    from mazelab.vision.annotate import annotate, write_image
    from mazelab.vision.calibrate import calibrate_for_maze
    from mazelab.vision.detect_blob import detect_blob
    from mazelab.vision.detect_paper import detect_paper

    maze = load_maze(args.maze)
    camera: Any
    if args.backend == "twin":
        world = twin_world(maze, args.seed)
        camera = twin_camera(world)
    else:
        camera = lab_camera(args.camera)
    try:
        frame = camera.grab()
    finally:
        camera.close()
    calibration = calibrate_for_maze(frame, maze)
    detections = {
        "paper": detect_paper(frame, calibration),
        "blob": detect_blob(frame, calibration),
    }
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "vision-check.png"
    write_image(path, annotate(frame, calibration, detections))
    print(
        f"calibration: {calibration.points} tape crossings, rms {calibration.rms_px:.2f} px, "
        f"{calibration.pixels_per_cell():.1f} px a cell"
    )
    for name, det in detections.items():
        where = f"cell {det.cell} at ({det.u:.1f}, {det.v:.1f}) px, confidence {det.confidence:.2f}"
        print(f"{name:5s} detector: {where if det.found else 'no robot found'}")
    if args.backend == "twin":
        print(f"true cell: {world.true_cell()}")
        world.close()
    print(f"wrote {path}")
    if not any(d.found for d in detections.values()):
        raise ConfigError("camera", "no robot in view")
    return 0
