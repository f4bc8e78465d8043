"""Options shared by the commands: lists that take `a,b,c`, `a b c` or both
(`--surfaces smooth,rough mixed`), the types every number option is read with (a count, a
seed, a port, a finite number: refused at parse time, in one line, before anything is
written), the maze, the link's speed and the twin's noise, which several commands take
alike; and the refusals every command makes the same way: a setting named by the option it
came from, an option the chosen backend does not use."""

from __future__ import annotations

import argparse
import contextlib
import math
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from typing import Any

from mazelab.errors import ConfigError
from mazelab.maze.io import load_maze
from mazelab.maze.model import Maze
from mazelab.vision.camera_profile import camera_profile_names

MAX_PORT = 65535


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


def maze_of(args: argparse.Namespace) -> Maze:
    """The maze `--maze` names; an unknown one, or a bad file, is refused naming `--maze`
    (a bad field inside the file keeps the file's name and field)."""
    with options_named(("maze",)):
        return load_maze(args.maze)


def add_baud_option(parser: argparse.ArgumentParser) -> None:
    """`--baud`, the serial link's speed."""
    parser.add_argument(
        "--baud", type=positive_int, default=300,
        help="the serial link's speed [baud] (%(default)s, the paper's RF link)",
    )  # fmt: skip


def add_noise_scale_option(parser: argparse.ArgumentParser, scope: str = "twin: ") -> None:
    """`--noise-scale`, every noise source of the twin at once."""
    parser.add_argument(
        "--noise-scale", type=finite_float, default=1.0,
        help=f"{scope}every noise source, times its calibrated size (%(default)s; 0: none)",
    )  # fmt: skip


def add_camera_profile_option(parser: argparse.ArgumentParser, scope: str = "twin: ") -> None:
    """`--camera-profile`, the twin camera's mounting and flaws."""
    parser.add_argument(
        "--camera-profile", default="ideal", metavar="PROFILE",
        help=f"{scope}the camera's mounting and flaws, {', '.join(camera_profile_names())} or "
        "a .yaml file (%(default)s)",
    )  # fmt: skip


TWIN_FAULT_OPTIONS = ("roughness_scale", "surface", "drift", "line_miss", "byte_loss", "reboots")
"""The destinations of `add_twin_fault_options`: fields of `TwinSettings` by the same names."""


def add_twin_fault_options(parser: argparse.ArgumentParser, scope: str = "twin: ") -> None:
    """The twin's obstacle surfaces and its faults: servo drift, missed tape, link byte loss,
    reboots (`mazelab run` and `mazelab twin serve` alike)."""
    parser.add_argument(
        "--roughness-scale", type=finite_float, default=1.0,
        help=f"{scope}rough obstacles' roughness, times their surface file's (%(default)s)",
    )  # fmt: skip
    parser.add_argument(
        "--surface", choices=["smooth", "rough"], help=f"{scope}every obstacle this surface"
    )
    for flag, what in _FAULT_CHANCES:
        parser.add_argument(flag, type=finite_float, default=0.0, help=f"{scope}{what}")


_FAULT_CHANCES = (  # (option, its help): each a float, 0 without the fault
    ("--drift", "servo gain difference (%(default)s)"),
    ("--line-miss", "chance that a tape crossing goes unseen (the robot loses count; %(default)s)"),
    ("--byte-loss", "link byte loss (%(default)s)"),
    ("--reboots", "chance that the robot reboots as a command reaches it (%(default)s)"),
)


def list_items(values: str | Sequence[str]) -> tuple[str, ...]:
    """The items of a list option, in order, empty ones dropped."""
    parts = [values] if isinstance(values, str) else list(values)
    return tuple(item.strip() for part in parts for item in part.split(",") if item.strip())


def _whole(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None


def _at_least(text: str, low: int, allowed: str) -> int:
    value = _whole(text)
    if value < low:
        raise argparse.ArgumentTypeError(f"{value} (allowed: {allowed})")
    return value


def positive_int(text: str) -> int:
    """An argparse type for counts (`--jobs`, `--seeds`, `--trials`): an integer >= 1."""
    return _at_least(text, 1, "1 or more")


def non_negative_int(text: str) -> int:
    """An argparse type for counts that may be 0 (`--interventions`, `--retries`)."""
    return _at_least(text, 0, "0 or more")


def seed_int(text: str) -> int:
    """An argparse type for seeds (`--seed`, `--first-seed`): an integer >= 0."""
    return _at_least(text, 0, "a whole number, 0 or more")


def port_number(text: str) -> int:
    """An argparse type for TCP ports: 0 (any free one) to 65535."""
    value = _whole(text)
    if not 0 <= value <= MAX_PORT:
        raise argparse.ArgumentTypeError(f"{value} (allowed: 0 to {MAX_PORT}, 0 for any free port)")
    return value


def finite_float(text: str) -> float:
    """An argparse type for numbers: a finite float (no nan, no inf); ranges are checked
    where the value is used."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text} (allowed: a finite number)")
    return value


NUMBER_TYPES: frozenset[Callable[[str], object]] = frozenset(
    {positive_int, non_negative_int, seed_int, port_number, finite_float}
)
"""The types every number option uses (a test walks the parsers for any other)."""


@contextlib.contextmanager
def options_named(
    fields: Iterable[str], renamed: Mapping[str, str] | None = None
) -> Iterator[None]:
    """A ConfigError raised inside, for a setting in `fields` (or `renamed`) and naming no
    file, names the option it came from as the user typed it (`--camera-profile`, not
    `camera_profile`; `renamed` maps a field to an option of another name); one from a file
    keeps the file's field name."""
    try:
        yield
    except ConfigError as exc:
        options = {field: "--" + field.replace("_", "-") for field in fields} | dict(renamed or {})
        if exc.source is not None or exc.field not in options:
            raise
        raise ConfigError(options[exc.field], exc.problem, allowed=exc.allowed) from None


def check_backend_options(
    args: argparse.Namespace,
    default_of: Callable[[str], Any],
    twin_only: Iterable[str],
    real_only: Iterable[str],
) -> None:
    """A ConfigError naming the first option given (not at its default) that the chosen
    `--backend` does not use: a twin's noise for the real robot, a serial port for the twin
    (it would be ignored without a word)."""
    unused = real_only if args.backend == "twin" else twin_only
    for dest in unused:
        if getattr(args, dest) != default_of(dest):
            other = "real" if args.backend == "twin" else "twin"
            raise ConfigError(
                "--" + dest.replace("_", "-"),
                f"is for --backend {other}, and this one is --backend {args.backend}",
                allowed=f"the options of --backend {args.backend}, or --backend {other}",
            )
