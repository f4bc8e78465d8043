"""Number options: each is read with one of the checked types, so that a bad value (a
negative seed, a port past 65535, nan) is refused at parse time in one line, before a run's
folder exists; values that only a run can check (ε, learner parameters) are refused in one
line too."""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from learners.schedule import EpsilonSchedule
from mazelab.cli.lists import (
    NUMBER_TYPES,
    finite_float,
    non_negative_int,
    port_number,
    positive_int,
    seed_int,
)
from mazelab.cli.main import main
from mazelab.errors import ConfigError
from mazelab.runs.config import RunConfig
from mazelab.simulation.factory import build_schedule
from mazelab.simulation.simulate import SimulationConfig
from tests.mazelab.cli.parsers import every_option
from twin.world import TwinConfig

NUMBER_OPTIONS = [
    (command, action)
    for command, action in every_option()
    if action.type is not None and action.type not in (str, Path)
]
# a value each type refuses, and one it takes
NumberType = Callable[[str], object]
REFUSED: dict[NumberType, str] = {
    positive_int: "0",
    non_negative_int: "-1",
    seed_int: "-1",
    port_number: "65536",
    finite_float: "nan",
}
TAKEN: dict[NumberType, tuple[str, object]] = {
    positive_int: ("1", 1),
    non_negative_int: ("0", 0),
    seed_int: ("0", 0),
    port_number: ("0", 0),
    finite_float: ("-0.25", -0.25),
}


def _id(item: tuple[str, argparse.Action]) -> str:
    return f"{item[0]} {item[1].option_strings[-1]}"


def test_the_walk_finds_number_options() -> None:
    flags = {_id(item) for item in NUMBER_OPTIONS}
    assert {"mazelab run --seed", "mazelab view --port", "mazelab run --alpha"} <= flags, flags


@pytest.mark.parametrize(("command", "action"), NUMBER_OPTIONS, ids=map(_id, NUMBER_OPTIONS))
def test_every_number_option_uses_a_checked_type(command: str, action: argparse.Action) -> None:
    assert action.type in NUMBER_TYPES, (
        f"`{command} {action.option_strings[-1]}` reads its value with {action.type!r}: "
        "use a type from mazelab.cli.lists (raw int and float take -1 and nan)"
    )


@pytest.mark.parametrize(("command", "action"), NUMBER_OPTIONS, ids=map(_id, NUMBER_OPTIONS))
def test_a_bad_number_is_one_line_at_parse_time(
    command: str,
    action: argparse.Action,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.chdir(tmp_path)
    flag = action.option_strings[-1]
    bad = REFUSED[action.type]  # type: ignore[index]  # argparse types its `type` loosely
    with pytest.raises(SystemExit) as exited:
        main([*command.split()[1:], flag, bad])
    err = capsys.readouterr().err
    assert exited.value.code == 2, f"`{command} {flag} {bad}` exited {exited.value.code}"
    assert err.count("\n") == 1, f"`{command} {flag} {bad}` printed {err!r}"
    assert f"argument {flag}" in err, err
    assert list(tmp_path.iterdir()) == [], (
        f"`{command} {flag} {bad}` wrote {list(tmp_path.iterdir())}"
    )


@pytest.mark.parametrize("kind", list(TAKEN), ids=lambda kind: kind.__name__)
def test_each_type_takes_its_edge_value(kind: NumberType) -> None:
    text, value = TAKEN[kind]
    assert kind(text) == value, f"{kind.__name__}({text!r}) gave {kind(text)!r}"


@pytest.mark.parametrize("text", ["inf", "-inf", "nan", "1e400", "x"])
def test_finite_float_refuses_what_is_not_a_finite_number(text: str) -> None:
    with pytest.raises(argparse.ArgumentTypeError):
        finite_float(text)


def test_epsilon_out_of_range_is_a_config_error_naming_epsilon() -> None:
    with pytest.raises(ConfigError) as raised:
        build_schedule({"start": 5.0, "step": 0.05, "floor": 0.1})
    assert raised.value.field == "epsilon"
    assert "5.0" in str(raised.value)
    assert build_schedule({"start": 0.9, "step": 0.05, "floor": 0.1}) == EpsilonSchedule()


def test_run_with_epsilon_out_of_range_is_one_line_and_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "run"
    argv = [
        "run",
        "--maze",
        "lab-6x6-6",
        "--trials",
        "1",
        "--epsilon-start",
        "5",
        "--out",
        str(out),
    ]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("mazelab: error: field 'epsilon': epsilon start 5.0"), err
    assert err.count("\n") == 1, err
    assert not out.exists(), "a refused run left a folder"


def test_simulate_with_epsilon_out_of_range_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["simulate", "--maze", "lab-6x6-6", "--seeds", "1", "--trials", "2",
            "--epsilon-floor", "0.95", "--out", str(tmp_path / "sim")]  # fmt: skip
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "field 'epsilon': epsilon floor 0.95 is above the start" in err, err


@pytest.mark.parametrize("seed", [-1, 1.5, True, "3"])
def test_a_config_refuses_a_seed_numpy_cannot_take(seed: object) -> None:
    with pytest.raises(ConfigError) as raised:
        RunConfig(maze="lab-6x6-6", seed=seed)  # type: ignore[arg-type]
    assert raised.value.field == "seed"
    with pytest.raises(ConfigError) as raised:
        SimulationConfig(maze="lab-6x6-6", first_seed=seed)  # type: ignore[arg-type]
    assert raised.value.field == "first_seed"


def test_twin_config_refuses_a_seed_numpy_cannot_take() -> None:
    with pytest.raises(ConfigError) as raised:
        TwinConfig(seed=-1)
    assert raised.value.field == "seed"
    numpy_seed: Any = np.int64(3)  # what a seeded stream hands out
    assert TwinConfig(seed=numpy_seed).seed == 3, "a numpy integer is a whole number too"


@pytest.mark.parametrize(
    "field", ["noise_scale", "roughness_scale", "line_miss", "drift", "camera_fps"]
)
def test_twin_config_refuses_nan(field: str) -> None:
    with pytest.raises(ConfigError) as raised:
        TwinConfig(**{field: math.nan})  # type: ignore[arg-type]
    assert raised.value.field == field
