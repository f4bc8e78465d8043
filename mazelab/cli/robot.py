"""`mazelab robot --port PORT hello|sense|move DIR|align|stop|status|trim [PER_MILLE]|ping [N]`:
the lab's link check, a robot squared on the grid, and the servo trim read or set."""

from __future__ import annotations

import argparse
from typing import Any

from mazelab.cli.lists import add_baud_option, non_negative_int, positive_int
from mazelab.directions import Direction
from mazelab.errors import ConfigError
from mazelab.interface.backends import serial_link
from mazelab.interface.manual import (
    align_text,
    format_readings,
    format_status,
    parse_trim,
    set_trim_text,
)
from mazelab.link.client import RetryPolicy, RobotClient
from mazelab.link.messages import TRIM_LIMIT_PER_MILLE
from mazelab.link.ping import ping, ping_lines

PING_COUNT = 10  # a SENSE exchange is 0.83 s of airtime at 300 baud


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
    p.add_argument(
        "command", choices=["hello", "sense", "move", "align", "stop", "status", "trim", "ping"]
    )
    p.add_argument(
        "value", nargs="?", metavar="DIRECTION|PER_MILLE|N",
        help="move: N, E, S or W; trim: the servo trim to set, per mille of speed "
        f"(-{TRIM_LIMIT_PER_MILLE} to {TRIM_LIMIT_PER_MILLE}; > 0 slows the left servo; 0 "
        "forgets the one learned, after trimming the servos by hand); trim alone prints it; "
        f"ping: SENSE exchanges to time and count ({PING_COUNT})",
    )  # fmt: skip
    p.set_defaults(handler=_robot)


def _direction(args: argparse.Namespace) -> Direction | None:
    """`move`'s direction; ConfigError when it is missing or not a direction."""
    if args.command != "move":
        return None
    if args.value is None:
        raise ConfigError("direction", "missing for move", allowed="N, E, S, W")
    try:
        return Direction.parse(args.value)
    except ValueError as exc:
        raise ConfigError("direction", str(exc)) from None


def _trim(args: argparse.Namespace) -> int | None:
    """`trim`'s per mille to set (None: print the trim); ConfigError when out of range."""
    if args.command != "trim" or args.value is None:
        return None
    return parse_trim(args.value)


def _pings(args: argparse.Namespace) -> int:
    """`ping`'s count of exchanges; ConfigError when it is not a whole number >= 1."""
    if args.value is None:
        return PING_COUNT
    try:
        return positive_int(args.value)
    except argparse.ArgumentTypeError as exc:
        raise ConfigError("ping", str(exc), allowed="a whole number >= 1") from None


def _robot(args: argparse.Namespace) -> int:
    direction, trim = _direction(args), _trim(args)
    pings = _pings(args) if args.command == "ping" else 0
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
        elif args.command == "align":
            print(align_text(client))
        elif args.command == "stop":
            client.stop()
            print("stopped")
        elif args.command == "status":
            print(format_status(client.status()))
        elif args.command == "trim":
            print(set_trim_text(client, trim))
        elif args.command == "ping":
            print("\n".join(ping_lines(ping(client, pings))))
        stats = client.stats.as_dict()
        print("link:", ", ".join(f"{k} {v:g}" for k, v in stats.items()))
    finally:
        link.close()
    return 0
