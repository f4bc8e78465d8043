"""Loading, saving and validating maze YAML."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from mazelab.errors import ConfigError, MazeError
from mazelab.maze.graph import shortest_path_length
from mazelab.maze.io import (
    bundled_maze_names,
    load_maze,
    maze_from_yaml,
    maze_to_yaml,
    resolve_maze_path,
    save_maze,
)
from mazelab.maze.model import Maze, Obstacle

WriteYaml = Callable[..., Path]
GOOD_MAP = "name: tiny\nmap: |\n  S.#\n  .R.\n  ..G\n"


def test_map_notation_gives_start_goal_and_surfaces() -> None:
    maze = maze_from_yaml(GOOD_MAP)
    assert (maze.rows, maze.cols) == (3, 3)
    assert maze.start == (0, 0)
    assert maze.goals == ((2, 2),)
    assert maze.surface_at((0, 2)) == "smooth"
    assert maze.surface_at((1, 1)) == "rough"
    assert maze.surface_at((1, 0)) is None


def test_explicit_form_equals_map_form() -> None:
    explicit = maze_from_yaml(
        "name: tiny\nrows: 3\ncols: 3\nstart: [0, 0]\ngoals: [[2, 2]]\n"
        "obstacles: [[0, 2], {cell: [1, 1], surface: rough}]\n"
    )
    assert explicit == maze_from_yaml(GOOD_MAP)


def test_save_then_load_round_trips(tmp_path: Path) -> None:
    maze = load_maze("lab-15x15")
    save_maze(maze, tmp_path / "copy.yaml", comment="a copy")
    again = load_maze(tmp_path / "copy.yaml")
    assert again == maze
    assert maze_to_yaml(maze).count("\n") >= maze.rows


def test_bundled_names_resolve() -> None:
    names = bundled_maze_names()
    assert {"dyna-18x12", "lab-15x15", "lab-6x6-6", "lab-6x6-12"} <= set(names)
    assert resolve_maze_path("lab-6x6-6").name == "lab-6x6-6.yaml"


def test_dyna_maze_is_the_papers() -> None:
    maze = load_maze("dyna-18x12")
    assert (maze.rows, maze.cols) == (12, 18)
    assert maze.start == (4, 0)
    assert set(maze.goals) == {(0, 16), (0, 17), (1, 16), (1, 17)}
    walls = {(r, c) for c in (4, 5) for r in range(2, 8)}
    walls |= {(r, c) for c in (10, 11) for r in (8, 9)}
    walls |= {(r, c) for c in (14, 15) for r in range(6)}
    assert maze.obstacle_cells == walls
    assert shortest_path_length(maze) == 27, "the paper's Fig. 4 shortest path is 27"


@pytest.mark.parametrize(
    ("name", "obstacles", "corner_start", "corner_goal"),
    [
        ("lab-15x15", 28, (14, 0), (0, 14)),
        ("lab-6x6-6", 6, (5, 0), (0, 5)),
        ("lab-6x6-12", 12, (5, 0), (0, 5)),
    ],
)
def test_lab_mazes_match_the_paper(
    name: str, obstacles: int, corner_start: tuple[int, int], corner_goal: tuple[int, int]
) -> None:
    maze = load_maze(name)
    assert len(maze.obstacles) == obstacles
    assert maze.start == corner_start
    assert maze.goals == (corner_goal,)
    manhattan = maze.rows + maze.cols - 2
    assert shortest_path_length(maze) > manhattan, f"{name}: the optimal path is trivial"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "map: |\n  S..\n  ..\n  ..G\n",
            r"maze\.yaml:3: field 'map': row 1 has 2 columns, expected 3",
        ),
        (
            "map: |\n  S.x\n  ..G\n",
            r"maze\.yaml:2: field 'map': row 0 col 2 has symbol 'x'.*allowed",
        ),
        ("map: |\n  ...\n  ..G\n", r"maze\.yaml:2: field 'map': no start cell"),
        ("map: |\n  S..\n  ...\n", r"maze\.yaml:2: field 'map': no goal cell"),
        ("map: |\n  S#.\n  #.G\n", r"maze\.yaml:1: field 'goals': no goal is reachable"),
        (
            "name: a\ncolour: red\nmap: [S.G]\n",
            r"maze\.yaml:2: field 'colour': unknown key.*allowed",
        ),
        (
            "rows: 3\ncols: 3\nstart: [0, 5]\ngoals: [[2, 2]]\n",
            r"maze\.yaml:3: field 'start': cell \[0, 5\] is outside the 3x3 maze"
            r".*allowed: row 0\.\.2",
        ),
        (
            "rows: 3\ncols: 3\nstart: [0, 0]\ngoals: [[2, 2]]\nobstacles: [[0, 0]]\n",
            r"maze\.yaml:3: field 'start': start \(0, 0\) lies on an obstacle",
        ),
        (
            "rows: 3\ncols: 3\nstart: [0, 0]\ngoals: []\n",
            r"maze\.yaml:4: field 'goals': the maze has no goal",
        ),
        (
            "rows: three\ncols: 3\nstart: [0, 0]\ngoals: [[1, 1]]\n",
            r"maze\.yaml:1: field 'rows': expected an integer",
        ),
        (
            "rows: 3\ncols: 3\nstart: 0\ngoals: [[1, 1]]\n",
            r"maze\.yaml:3: field 'start': expected \[row, col\]",
        ),
        (
            "rows: 3\ncols: 3\nstart: [0, 0]\ngoals: [[1, 1]]\n"
            "obstacles: [{cell: [0, 1], surface: wet}]\n",
            r"maze\.yaml:5: field 'obstacles': surface 'wet' \(allowed: smooth, rough\)",
        ),
        ("map: [S.G\n", r"maze\.yaml:2: field 'yaml': not valid YAML"),
        ("- a\n- b\n", r"maze\.yaml:1: field 'top level': expected a mapping"),
        (
            "map: [S.G]\nrows: 1\n",
            r"maze\.yaml:2: field 'rows': cannot be given together with 'map'",
        ),
        (
            "cell_size_m: 9\nmap: [S.G]\n",
            r"maze\.yaml:1: field 'cell_size_m': 9.0 m is out of range",
        ),
    ],
)
def test_bad_maze_files_give_pinned_messages(
    write_yaml: WriteYaml, text: str, message: str
) -> None:
    path = write_yaml(text)
    with pytest.raises(MazeError, match=message):
        load_maze(path)


def test_error_is_one_line(write_yaml: WriteYaml) -> None:
    path = write_yaml("map: |\n  S..\n  ..\n")
    with pytest.raises(MazeError) as info:
        load_maze(path)
    assert "\n" not in str(info.value)


def test_unknown_name_lists_the_bundled_mazes() -> None:
    with pytest.raises(ConfigError, match=r"unknown maze 'nope'.*lab-15x15"):
        load_maze("nope")


def test_missing_file_is_named() -> None:
    with pytest.raises(ConfigError, match=r"file /no/such/maze\.yaml does not exist"):
        load_maze("/no/such/maze.yaml")


def test_a_folder_given_as_a_maze_is_named_as_a_folder(tmp_path: Path) -> None:
    allowed = r"\(allowed: a path to a \.yaml file or one of "
    with pytest.raises(ConfigError, match=r"is a folder " + allowed):
        load_maze(tmp_path)


def test_maze_is_frozen_and_hashable() -> None:
    maze = Maze(2, 2, (0, 0), ((1, 1),), (Obstacle((0, 1)),))
    with pytest.raises(AttributeError):
        maze.rows = 3  # type: ignore[misc]
    assert hash(maze) == hash(Maze(2, 2, (0, 0), ((1, 1),), (Obstacle((0, 1)),)))
