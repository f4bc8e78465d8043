"""Option types shared by the commands: lists that take `a,b,c`, `a b c` or both
(`--surfaces smooth,rough mixed`), and counts that must be positive."""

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
