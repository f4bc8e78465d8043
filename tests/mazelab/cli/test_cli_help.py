"""Every option of every command says what it is in `--help`, and shows its default."""

from __future__ import annotations

import argparse
from collections.abc import Iterator
from pathlib import Path

import pytest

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


def _options() -> Iterator[tuple[str, argparse.Action]]:
    for command, parser in _commands(build_parser()):
        for action in parser._actions:
            if action.option_strings and not isinstance(action, argparse._HelpAction):
                yield command, action


def _shown(default: object) -> list[str]:
    """What of a default its help must show: each item of a list option's."""
    if isinstance(default, list | tuple):
        return [str(item) for item in default]
    return [str(default)]


OPTIONS = sorted(_options(), key=lambda item: (item[0], item[1].option_strings[0]))


@pytest.mark.parametrize(
    ("command", "action"), OPTIONS, ids=[f"{c} {a.option_strings[-1]}" for c, a in OPTIONS]
)
def test_every_option_has_help_that_shows_its_default(
    command: str, action: argparse.Action
) -> None:
    flag = action.option_strings[-1]
    assert action.help, f"`{command} {flag}` has no help"
    assert action.help != argparse.SUPPRESS, f"`{command} {flag}` is hidden from --help"
    text = action.help % {**vars(action), "prog": command}
    if action.default is None or isinstance(action.default, bool) or action.required:
        return  # nothing to show: no value unless given, a flag, or one that must be given
    default = action.default if not isinstance(action.default, Path) else str(action.default)
    for shown in _shown(default):
        assert shown in text, f"`{command} {flag}`: help {text!r} does not show the default {shown}"


def test_the_walk_reaches_the_nested_commands() -> None:
    commands = {command for command, _ in OPTIONS}
    assert {"mazelab run", "mazelab study camera", "mazelab twin serve"} <= commands
