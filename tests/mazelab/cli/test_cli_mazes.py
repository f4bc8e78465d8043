"""`mazelab mazes list|show|validate` and the CLI's one-line errors."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from mazelab.cli.main import main
from mazelab.cli.mazes import SHOWN_PROBLEMS

WriteYaml = Callable[..., Path]


def test_list_names_every_bundled_maze(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["mazes", "list"]) == 0
    out = capsys.readouterr().out
    for name in ("dyna-18x12", "lab-15x15", "lab-6x6-6", "lab-6x6-12"):
        assert name in out


def test_show_prints_map_and_shortest_path(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["mazes", "show", "dyna-18x12"]) == 0
    out = capsys.readouterr().out
    assert "shortest path: 27 moves" in out
    assert "obstacles: 28" in out
    assert out.count("o") >= 26


def test_validate_bad_file_exits_2_with_one_line(
    write_yaml: WriteYaml, capsys: pytest.CaptureFixture[str]
) -> None:
    path = write_yaml("map: |\n  S.G\n  ..\n")
    assert main(["mazes", "validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "maze.yaml:3: field 'map': row 1 has 2 columns" in err
    assert "Traceback" not in err


def test_validate_good_file(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["mazes", "validate", "lab-6x6-12"]) == 0
    assert "ok" in capsys.readouterr().out


def test_usage_error_is_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as info:
        main(["mazes", "frobnicate"])
    assert info.value.code == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_validate_prints_every_problem_a_line_each(
    write_yaml: WriteYaml, capsys: pytest.CaptureFixture[str]
) -> None:
    path = write_yaml("foo: 1\nmap: |\n  S.X\n  ..\n  ..G\n")
    assert main(["mazes", "validate", str(path)]) == 2
    out, err = capsys.readouterr()
    lines = err.splitlines()
    assert out == "", "a refused maze printed 'ok'"
    assert lines == [
        f"mazelab: error: {path}:1: field 'foo': unknown key (allowed: cell_size_in, "
        "cell_size_m, cols, description, goals, map, name, obstacles, rows, start)",
        f"mazelab: error: {path}:3: field 'map': row 0 col 2 has symbol 'X' (allowed: '.' free, "
        "'#' obstacle, 'R' rough obstacle, 'S' start, 'G' goal)",
        f"mazelab: error: {path}:4: field 'map': row 1 has 2 columns, expected 3 like row 0",
    ], err


def test_validate_caps_a_long_list(
    write_yaml: WriteYaml, capsys: pytest.CaptureFixture[str]
) -> None:
    path = write_yaml("map: |\n  S" + "x" * 30 + "G\n")
    assert main(["mazes", "validate", str(path)]) == 2
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == SHOWN_PROBLEMS + 1, lines
    assert lines[-1] == f"mazelab: error: and {30 - SHOWN_PROBLEMS} more problems in {path}"


def test_validate_checks_every_file_given(
    write_yaml: WriteYaml, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = write_yaml("map: |\n  S.X\n  ..G\n", name="bad.yaml")
    assert main(["mazes", "validate", "lab-6x6-6", str(bad), "lab-15x15"]) == 2
    out, err = capsys.readouterr()
    assert out.splitlines() == [
        "lab-6x6-6: ok (6x6, 6 obstacles)",
        "lab-15x15: ok (15x15, 28 obstacles)",
    ], out
    assert err.splitlines()[-1] == "mazelab: error: 1 of 3 mazes refused", err
    assert f"{bad}:2: field 'map': row 0 col 2 has symbol 'X'" in err, err
    assert main(["mazes", "validate", "lab-6x6-6", "lab-15x15"]) == 0
