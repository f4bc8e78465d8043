"""Every option of every command says what it is in `--help`, and shows its default."""

from __future__ import annotations

import argparse
from pathlib import Path

import pytest

from tests.mazelab.cli.parsers import every_option


def _shown(default: object) -> list[str]:
    """What of a default its help must show: each item of a list option's."""
    if isinstance(default, list | tuple):
        return [str(item) for item in default]
    return [str(default)]


OPTIONS = every_option()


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
    if (
        action.default in (None, argparse.SUPPRESS)
        or isinstance(action.default, bool)
        or action.required
    ):
        return  # nothing to show: no value unless given, a flag, one that must be given, --version
    default = action.default if not isinstance(action.default, Path) else str(action.default)
    for shown in _shown(default):
        assert shown in text, f"`{command} {flag}`: help {text!r} does not show the default {shown}"


def test_the_walk_reaches_the_nested_commands() -> None:
    commands = {command for command, _ in OPTIONS}
    assert {"mazelab run", "mazelab study camera", "mazelab twin serve"} <= commands
