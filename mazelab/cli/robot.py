"""`mazelab robot --port PORT hello|sense|move DIR|stop|status`: the lab's link check."""

from __future__ import annotations

import argparse
from typing import Any

from mazelab.cli.lists import add_baud_option, non_negative_int
from mazelab.directions import Direction
from mazelab.errors import ConfigError
from mazelab.interface.backends import serial_link
from mazelab.interface.manual import format_readings, format_status
from mazelab.link.client import RetryPolicy, RobotClient


def register(sub: Any) -> None:
    """Add `robot`."""
    p = sub.add_parser("robot", help="talk to a robot over a serial port")
    p.add_argument("--port", required=True, help="device path or pyserial URL")
    add_baud_option(p)
    p.add_argument(
        "--retries",
        type=non_negative_int,
        default=3,
        help="retries after a silent timeout before giving up (%(default)s)",
    )
    p.add_argument("command", choices=["hello", "sense", "move", "stop", "status"])
    p.add_argument("direction", nargs="?", help="N, E, S or W (for move)")
    p.set_defaults(handler=_robot)


def _robot(args: argparse.Namespace) -> int:
    if args.command == "move" and args.direction is None:
        raise ConfigError("direction", "missing for move", allowed="N, E, S, W")
    direction = None
    if args.direction is not None:
        try:
            direction = Direction.parse(args.direction)
        except ValueError as exc:
            raise ConfigError("direction", str(exc)) from None
    link = serial_link(args.port, args.baud)
    try:
        client = RobotClient(link, RetryPolicy(retries=args.retries))
        hello = client.hello()
        print(
            f"robot: firmware {hello.firmware}, protocol {hello.version}, "
            f"boot id {hello.boot_id:04x}"
        )
        if args.command == "sense":
            print(format_readings(client.sense()))
        elif args.command == "move":
            assert direction is not None
            result = client.move(direction)
            print(
                f"move {direction.name}: {result.outcome.name} in {result.duration_s:.2f} s; "
                f"heading {result.readings.heading.name}"
            )
        elif args.command == "stop":
            client.stop()
            print("stopped")
        elif args.command == "status":
            print(format_status(client.status()))
        stats = client.stats.as_dict()
        print("link:", ", ".join(f"{k} {v:g}" for k, v in stats.items()))
    finally:
        link.close()
    return 0
