"""A walk over the CLI's parsers: every command and every option (argparse lists its
actions nowhere public)."""

from __future__ import annotations

import argparse
from collections.abc import Iterator

from mazelab.cli.main import build_parser


def _commands(
    parser: argparse.ArgumentParser, name: str = "mazelab"
) -> Iterator[tuple[str, argparse.ArgumentParser]]:
    """(command line, parser) of the parser and of every subcommand below it."""
    yield name, parser
    for action in parser._actions:  # argparse lists its actions nowhere public
        if isinstance(action, argparse._SubParsersAction):
            for sub_name, sub in action.choices.items():
                yield from _commands(sub, f"{name} {sub_name}")


def every_option() -> list[tuple[str, argparse.Action]]:
    """(command line, action) of every option of every command, sorted by command and flag."""
    return sorted(_options(), key=lambda item: (item[0], item[1].option_strings[0]))


def _options() -> Iterator[tuple[str, argparse.Action]]:
    for command, parser in _commands(build_parser()):
        for action in parser._actions:
            if action.option_strings and not isinstance(action, argparse._HelpAction):
                yield command, action
