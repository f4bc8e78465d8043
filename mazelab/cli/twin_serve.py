"""`mazelab twin serve --pty`: a twin robot behind a pseudo-terminal."""

from __future__ import annotations

import argparse
import contextlib
import signal
import sys
from typing import Any

from mazelab.cli.lists import (
    TWIN_FAULT_OPTIONS,
    add_baud_option,
    add_camera_profile_option,
    add_maze_option,
    add_noise_scale_option,
    add_twin_fault_options,
    finite_float,
    maze_of,
    options_named,
    port_number,
    seed_int,
)
from mazelab.errors import ConfigError
from mazelab.interface.backends import camera_http_server, twin_pty_server
from mazelab.runs.settings import TwinSettings

SETTINGS = ("noise_scale", "camera_profile", *TWIN_FAULT_OPTIONS)  # TwinSettings' fields


def register(sub: Any) -> None:
    """Add `twin serve`."""
    twin = sub.add_parser("twin", help="the digital twin as a stand-alone robot")
    actions = twin.add_subparsers(dest="action", required=True, parser_class=type(twin))
    serve = actions.add_parser("serve", help="serve a twin robot on a serial device")
    serve.add_argument("--pty", action="store_true", help="on a new pseudo-terminal (required)")
    add_maze_option(serve, "lab-15x15")
    serve.add_argument(
        "--seed",
        type=seed_int,
        default=0,
        help="the seed of its noise and its faults (%(default)s)",
    )
    serve.add_argument(
        "--speed", type=finite_float, default=1.0, help="times faster than real time (%(default)s)"
    )
    add_baud_option(serve)
    add_noise_scale_option(serve, scope="")
    add_twin_fault_options(serve, scope="")
    add_camera_profile_option(serve, scope="the --camera-port camera: ")
    serve.add_argument(
        "--silent-after", type=finite_float, default=None, metavar="SECONDS",
        help="the robot stops answering for good this many seconds of its time after the "
        "host's first byte (a flat battery, a radio out of range)",
    )  # fmt: skip
    serve.add_argument(
        "--echo", action="store_true",
        help="host and robot each hear their own bytes as they go out, as radios whose "
        "receiver sits beside their transmitter on one frequency do",
    )  # fmt: skip
    serve.add_argument(
        "--idle-noise", type=finite_float, default=0.0, metavar="CHANCE",
        help="each byte time a sender is silent, its receiver puts out a noise byte with this "
        "chance, as a radio receiver without squelch does (%(default)s)",
    )  # fmt: skip
    serve.add_argument(
        "--camera-drops", type=finite_float, default=0.0, metavar="CHANCE",
        help="the --camera-port camera: chance that a frame asked for is dropped (HTTP 503), "
        "as a USB camera drops one now and then (%(default)s)",
    )  # fmt: skip
    serve.add_argument(
        "--camera-port",
        type=port_number,
        default=None,
        help="also serve the overhead camera at http://127.0.0.1:PORT/frame.png (0: any port)",
    )
    serve.set_defaults(handler=_serve)


def _serve(args: argparse.Namespace) -> int:
    if not args.pty:
        raise ConfigError("--pty", "missing", allowed="--pty (the only transport so far)")
    if args.speed <= 0:
        raise ConfigError("--speed", f"{args.speed}", allowed="> 0")
    for name, given in (("--camera-profile", args.camera_profile != "ideal"),
                        ("--camera-drops", args.camera_drops != 0.0)):  # fmt: skip
        if given and args.camera_port is None:
            raise ConfigError(
                name, "given without --camera-port, so no camera is served",
                allowed="--camera-port PORT with it",
            )  # fmt: skip
    if args.silent_after is not None and not args.silent_after > 0:
        raise ConfigError("--silent-after", f"{args.silent_after}", allowed="> 0 seconds")
    with options_named(SETTINGS):
        settings = TwinSettings(**{name: getattr(args, name) for name in SETTINGS})
    with options_named((), {"frame_drop": "--camera-drops", "idle_noise": "--idle-noise"}):
        server = twin_pty_server(
            maze_of(args), args.seed, settings, args.speed, args.baud, args.silent_after,
            args.camera_drops, args.echo, args.idle_noise,
        )  # fmt: skip
    signal.signal(signal.SIGTERM, lambda *_: server.stop())
    print(
        f"twin robot on {server.device} (maze {args.maze}, {args.baud} baud, speed "
        f"x{args.speed:g}{_faults_text(settings)}"
        + ("" if args.silent_after is None else f", silent after {args.silent_after:g} s")
        + (", echo" if args.echo else "")
        + ("" if not args.idle_noise else f", idle noise {args.idle_noise:g}")
        + ("" if not args.camera_drops else f", camera drops {args.camera_drops:g}")
        + ")"
    )
    camera = None
    if args.camera_port is not None:
        camera = camera_http_server(server.render, args.camera_port)
        camera.start()
        print(f"camera on snapshot:{camera.url} (and as a stream: {camera.stream_url})")
    print("connect with: mazelab robot --port", server.device, "hello    (Ctrl-C stops)")
    sys.stdout.flush()
    try:
        with contextlib.suppress(KeyboardInterrupt):
            server.serve()
    finally:
        if camera is not None:
            camera.close()
    print(_closing_line(server, args, camera is not None))
    return 0


def _closing_line(server: Any, args: argparse.Namespace, camera: bool) -> str:
    """What the stopped server served and what went wrong on the way."""
    counted, air = server.counters, server.air
    parts = [
        f"served {counted.bytes_to_robot} bytes to the robot and {counted.bytes_to_host} to "
        f"the host; {counted.dropped} lost on the air, {counted.reboots} reboots"
    ]
    if args.echo:
        parts.append(f"echoed back {air.echoed_to_host} to the host, {air.echoed_to_robot} to "
                     "the robot")  # fmt: skip
    if args.idle_noise:
        parts.append(f"noise bytes {air.noise_to_host} to the host, {air.noise_to_robot} to "
                     "the robot")  # fmt: skip
    if server.silent:
        parts.append("the robot had fallen silent")
    if camera:
        parts.append(f"camera frames {server.frames_served} served, {server.frames_dropped} "
                     "dropped")  # fmt: skip
    return "; ".join(parts)


def _faults_text(settings: TwinSettings) -> str:
    """The faults and surfaces that differ from a plain twin, as `, name value` parts."""
    plain = TwinSettings()
    parts = [
        f", {name.replace('_', ' ')} {getattr(settings, name)}"
        for name in (*TWIN_FAULT_OPTIONS, "camera_profile")
        if getattr(settings, name) != getattr(plain, name)
    ]
    return "".join(parts)
