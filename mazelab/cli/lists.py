"""Options shared by the commands: lists that take `a,b,c`, `a b c` or both
(`--surfaces smooth,rough mixed`), counts that must be positive, and the maze, the link's
speed and the twin's noise, which several commands take alike."""

from __future__ import annotations

import argparse
from collections.abc import Sequence


def add_list_option(
    parser: argparse.ArgumentParser, flag: str, default: str, description: str
) -> None:
    """An option whose values are split on commas and spaces; `default` is comma-separated."""
    parser.add_argument(
        flag, nargs="+", default=[default], metavar="ITEM", help=f"{description} ({default})"
    )


def add_maze_option(parser: argparse.ArgumentParser, default: str) -> None:
    """`--maze NAME|FILE.yaml`."""
    parser.add_argument("--maze", default=default, help="bundled name or YAML path (%(default)s)")


def add_baud_option(parser: argparse.ArgumentParser) -> None:
    """`--baud`, the serial link's speed."""
    parser.add_argument(
        "--baud", type=int, default=300,
        help="the serial link's speed [baud] (%(default)s, the paper's RF link)",
    )  # fmt: skip


def add_noise_scale_option(parser: argparse.ArgumentParser, scope: str = "twin: ") -> None:
    """`--noise-scale`, every noise source of the twin at once."""
    parser.add_argument(
        "--noise-scale", type=float, default=1.0,
        help=f"{scope}every noise source, times its calibrated size (%(default)s; 0: none)",
    )  # fmt: skip


def list_items(values: str | Sequence[str]) -> tuple[str, ...]:
    """The items of a list option, in order, empty ones dropped."""
    parts = [values] if isinstance(values, str) else list(values)
    return tuple(item.strip() for part in parts for item in part.split(",") if item.strip())


def positive_int(text: str) -> int:
    """An argparse type for counts (`--jobs`, `--seeds`, `--trials`): an integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value} (allowed: 1 or more)")
    return value
