"""Entry point of the `mazelab` command: parse, dispatch, turn errors into one line and exit 2."""

from __future__ import annotations

import argparse
import logging
import os
import sys
from collections.abc import Sequence
from typing import NoReturn

from mazelab import __version__
from mazelab.cli import (
    manual,
    mazes,
    reproduce,
    robot,
    run,
    simulate,
    study,
    twin_serve,
    view,
    vision,
)
from mazelab.errors import EXIT_BAD_INPUT, MazelabError

_COMMANDS = (run, manual, simulate, study, reproduce, mazes, robot, twin_serve, vision, view)


class OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line on stderr with exit status 2."""

    def error(self, message: str) -> NoReturn:
        """Print `prog: error: message` and exit 2."""
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message} (see --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """The full parser with every subcommand registered."""
    parser = OneLineParser(
        prog="mazelab",
        description="Digital twin and host loop of a maze-learning robot.",
    )
    parser.add_argument("--debug", action="store_true", help="show tracebacks and debug logs")
    parser.add_argument("-v", "--verbose", action="store_true", help="log progress details")
    parser.add_argument(
        "--version", action="version", version=f"mazelab {__version__}", help="print the version"
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=OneLineParser)
    for module in _COMMANDS:
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the process exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    level = logging.DEBUG if args.debug else (logging.INFO if args.verbose else logging.WARNING)
    logging.basicConfig(level=level, format="%(levelname)s %(name)s: %(message)s")
    try:
        return int(args.handler(args) or 0)
    except BrokenPipeError:  # output piped into `head` and friends: stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except MazelabError as exc:
        if args.debug:
            raise
        print(f"mazelab: error: {_one_line(exc)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as exc:
        if args.debug:
            raise
        print(f"mazelab: error: {_one_line(exc)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt as exc:
        detail = f": {exc}" if str(exc) else ""
        print(f"mazelab: interrupted{detail}", file=sys.stderr)
        return 130


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split())


if __name__ == "__main__":
    sys.exit(main())
