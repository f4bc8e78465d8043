"""`mazelab manual`: drive the robot by hand, read its sensors, see the camera's view."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from mazelab.cli.lists import (
    add_baud_option,
    add_maze_option,
    add_noise_scale_option,
    check_backend_options,
    maze_of,
    seed_int,
)
from mazelab.runs.config import BACKENDS, RunConfig
from mazelab.runs.settings import LabSettings, TwinSettings


def register(sub: Any) -> None:
    """Add `manual`."""
    p = sub.add_parser(
        "manual", help="drive the robot N/E/S/W, read sensors, see the vision position"
    )
    p.add_argument("--backend", default="twin", choices=BACKENDS, help="(%(default)s)")
    add_maze_option(p, "lab-15x15")
    p.add_argument("--seed", type=seed_int, default=0, help="twin: its noise seed (%(default)s)")
    p.add_argument("--port", help="real: serial port or pyserial URL")
    add_baud_option(p)
    p.add_argument(
        "--camera",
        default="0",
        help="real: device index, stream URL, snapshot:URL, video or image file (%(default)s)",
    )
    add_noise_scale_option(p)
    p.set_defaults(handler=_manual, default_of=p.get_default)


def _manual(args: argparse.Namespace) -> int:
    from mazelab.interface.backends import open_backend
    from mazelab.interface.manual import ManualSession

    check_backend_options(args, args.default_of, ("seed", "noise_scale"), ("port", "camera"))
    config = RunConfig(
        maze=args.maze,
        backend=args.backend,
        seed=args.seed,
        baud=args.baud,
        twin=TwinSettings(noise_scale=args.noise_scale),
        lab=LabSettings(port=args.port, camera=args.camera),
    )
    maze = maze_of(args)
    session = ManualSession(open_backend(config, maze), maze)
    interactive = sys.stdin.isatty()
    try:
        print(session.greeting)
        print(session.where())
        while True:
            if interactive:
                print("manual> ", end="", flush=True)
            line = sys.stdin.readline()
            if not line:
                break
            answer = session.execute(line)
            if answer is None:
                break
            print(answer, flush=True)
    finally:
        session.close()
    return 0
