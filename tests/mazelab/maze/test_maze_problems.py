"""`maze_problems`: every problem of a maze file, the first the one `load_maze` raises."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from mazelab.errors import ConfigError
from mazelab.maze.io import bundled_maze_names, load_maze, maze_problems

WriteYaml = Callable[..., Path]

MALFORMED = {
    "bad symbols and a short row": "map: |\n  S..X\n  ...\n  ..GY\n",
    "unknown keys": "name: m\nfoo: 1\nbar: 2\nmap: |\n  S.G\n",
    "missing fields": "rows: 3\ncols: 3\n",
    "mixed notations": "rows: 3\nstart: [0, 0]\nmap: |\n  S.G\n",
    "no start, no goal": "map: |\n  ...\n  .#.\n",
    "two starts": "map: |\n  S.S\n  ..G\n",
    "unsolvable": "map: |\n  S#\n  #G\n",
    "not YAML": "map: [\n",
    "not a mapping": "- 1\n- 2\n",
    "start off the maze": "rows: 2\ncols: 2\nstart: [5, 0]\ngoals: [[1, 1]]\n",
    "a bad field beside missing ones": "rows: 3\ncols: x\n",
    "bad fields": "rows: 0\ncols: 3\nstart: [0]\ngoals: [[2, 2]]\nname: 7\n",
    "a bad cell size with a map": "cell_size_m: wide\nmap: |\n  S.G\n",
}


@pytest.mark.parametrize("name", bundled_maze_names())
def test_a_bundled_maze_has_no_problem(name: str) -> None:
    assert maze_problems(name) == [], f"bundled maze {name} reported problems"


@pytest.mark.parametrize("case", sorted(MALFORMED))
def test_first_problem_is_what_load_maze_raises(case: str, write_yaml: WriteYaml) -> None:
    path = write_yaml(MALFORMED[case])
    with pytest.raises(ConfigError) as raised:
        load_maze(path)
    problems = maze_problems(path)
    assert problems, f"{case}: load_maze refuses it but maze_problems found nothing"
    assert str(problems[0]) == str(raised.value), f"{case}: the first problem differs"
    assert all(str(p).startswith(f"{path}") for p in problems), f"{case}: a problem names no file"


def test_every_bad_row_and_symbol_is_reported_with_its_line(write_yaml: WriteYaml) -> None:
    path = write_yaml("name: m\nmap: |\n  S..X\n  ...\n  ..GY\n  .Z.\n")
    found = [(p.line, p.problem) for p in maze_problems(path)]
    assert found == [
        (3, "row 0 col 3 has symbol 'X'"),
        (4, "row 1 has 3 columns, expected 4 like row 0"),
        (5, "row 2 col 3 has symbol 'Y'"),
        (6, "row 3 has 3 columns, expected 4 like row 0"),
        (6, "row 3 col 1 has symbol 'Z'"),
    ], found


def test_every_bad_key_is_reported_in_file_order(write_yaml: WriteYaml) -> None:
    path = write_yaml("zeta: 1\nrows: 3\nalpha: 2\ncols: 3\n")
    found = [(p.field, p.problem, p.line) for p in maze_problems(path)]
    assert found == [
        ("zeta", "unknown key", 1),
        ("alpha", "unknown key", 3),
        ("start", "missing", None),
        ("goals", "missing", None),
    ], found


def test_missing_file_is_one_problem() -> None:
    problems = maze_problems("no-such-maze.yaml")
    assert len(problems) == 1, problems
    assert problems[0].field == "maze", problems


def test_every_malformed_field_is_reported_with_its_line(write_yaml: WriteYaml) -> None:
    path = write_yaml(
        "rows: 3\ncols: 3\nstart: [0, 0]\ngoals: [[2, 2], [9]]\nobstacles:\n  - [1, 1]\n"
        "  - [1, x]\n  - {cell: [0, 2], surface: shiny}\nname: 7\n"
    )
    found = [(p.line, p.field, p.problem) for p in maze_problems(path)]
    assert found == [
        (9, "name", "expected a string, got 7"),
        (4, "goals", "expected [row, col] integers, got [9]"),
        (7, "obstacles", "expected [row, col] integers, got [1, 'x']"),
        (8, "obstacles", "surface 'shiny'"),
    ], found


def test_a_malformed_field_is_reported_beside_the_missing_ones(write_yaml: WriteYaml) -> None:
    path = write_yaml("rows: -3\ncols: 2.5\n")
    found = [(p.field, p.problem) for p in maze_problems(path)]
    assert found == [
        ("start", "missing"),
        ("goals", "missing"),
        ("rows", "-3 is out of range"),
        ("cols", "expected an integer, got 2.5"),
    ], found
