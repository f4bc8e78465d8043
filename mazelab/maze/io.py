"""Load and save mazes as YAML; bundled maze names resolve through importlib.resources."""

from __future__ import annotations

import dataclasses
import os
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from mazelab.errors import ConfigError, MazeError
from mazelab.maze.fields import read_fields
from mazelab.maze.map_notation import map_problems, maze_from_map, maze_to_map_rows
from mazelab.maze.model import Maze

_MAP_KEYS = frozenset({"name", "description", "cell_size_m", "cell_size_in", "map"})
_EXPLICIT_KEYS = frozenset(
    {"name", "description", "cell_size_m", "cell_size_in", "rows", "cols", "start", "goals"}
    | {"obstacles"}
)
_ALL_KEYS = _MAP_KEYS | _EXPLICIT_KEYS


def bundled_maze_names() -> list[str]:
    """Names of the mazes shipped in assets/mazes."""
    folder = resources.files("assets") / "mazes"
    return sorted(
        p.name.removesuffix(".yaml") for p in folder.iterdir() if p.name.endswith(".yaml")
    )


def resolve_maze_path(name_or_path: str | os.PathLike[str]) -> Path:
    """A bundled maze name ('lab-15x15') or a file path, as a path to a YAML file."""
    text = os.fspath(name_or_path)
    path = Path(text)
    if path.suffix in (".yaml", ".yml") or os.sep in text or path.exists():
        if path.is_dir():
            raise ConfigError("maze", f"{text} is a folder", allowed=_bundled_text())
        if not path.is_file():
            raise ConfigError("maze", f"file {text} does not exist", allowed=_bundled_text())
        return path
    bundled = resources.files("assets") / "mazes" / f"{text}.yaml"
    if not bundled.is_file():
        raise ConfigError("maze", f"unknown maze {text!r}", allowed=_bundled_text())
    return Path(str(bundled))


def load_maze(name_or_path: str | os.PathLike[str]) -> Maze:
    """Load a maze by bundled name or path; errors name the file, line, field and allowed values."""
    path = resolve_maze_path(name_or_path)
    text = path.read_text(encoding="utf-8")
    maze = maze_from_yaml(text, source=str(path))
    if not maze.name:
        maze = dataclasses.replace(maze, name=path.stem)
    return maze


def maze_from_yaml(text: str, source: str = "<string>") -> Maze:
    """Parse maze YAML text; `source` names it in error messages."""
    data, lines, nodes = _parse(text, source)
    try:
        return _maze_from_data(data, lines, nodes)
    except ConfigError as exc:
        raise _located(exc, source, lines) from None


def maze_problems(name_or_path: str | os.PathLike[str]) -> list[ConfigError]:
    """Every problem of a maze file that can be told apart, each naming the file and line
    (empty if the maze loads): all bad keys, every field that is malformed on its own (each
    bad goal and obstacle), and all bad rows and symbols of a map; a maze whose fields parse
    is then checked as `load_maze` checks it (its first problem)."""
    try:
        path = resolve_maze_path(name_or_path)
        source = str(path)
        data, lines, nodes = _parse(path.read_text(encoding="utf-8"), source)
    except ConfigError as exc:
        return [exc]
    problems: list[ConfigError] = list(key_problems(data, lines))
    problems += read_fields(data, nodes)[1]  # each field present, on its own
    if "map" in data and not any(p.field == "map" for p in problems):
        problems += map_problems(data["map"], _first_map_row_line(nodes["map"]))
    if not problems:  # the checks of a whole maze, on the fields already read
        try:
            _maze_from_data(data, lines, nodes)
        except ConfigError as exc:
            problems.append(exc)
    return [_located(p, source, lines) for p in problems]


def _parse(text: str, source: str) -> tuple[dict[str, Any], dict[str, int], dict[str, Any]]:
    """The YAML mapping, the line of each key and each key's node."""
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = mark.line + 1 if mark is not None else None
        problem = str(getattr(exc, "problem", None) or exc).splitlines()[0]
        raise MazeError("yaml", f"not valid YAML: {problem}", source=source, line=line) from None
    if not isinstance(data, dict) or not isinstance(root, yaml.MappingNode):
        raise MazeError("top level", "expected a mapping of fields", source=source, line=1)
    lines = {str(k.value): k.start_mark.line + 1 for k, _ in root.value}
    nodes = {str(k.value): v for k, v in root.value}
    return data, lines, nodes


def _located(exc: ConfigError, source: str, lines: dict[str, int]) -> ConfigError:
    """`exc` naming `source` and a line: its own, its field's, or the map's."""
    if exc.source is not None:
        return exc
    return exc.located(source, exc.line or lines.get(exc.field) or lines.get("map"))


def key_problems(data: dict[str, Any], lines: dict[str, int]) -> list[MazeError]:
    """Every unknown, clashing or missing top-level key of a maze mapping, in file order."""
    problems = [
        MazeError(str(k), "unknown key", allowed=", ".join(sorted(_ALL_KEYS)), line=lines.get(k))
        for k in data
        if k not in _ALL_KEYS
    ]
    if "map" in data:
        problems += [
            MazeError(str(k), "cannot be given together with 'map'", line=lines.get(k))
            for k in data
            if k in _EXPLICIT_KEYS - _MAP_KEYS
        ]
    else:
        problems += [
            MazeError(key, "missing", allowed="either 'map' or rows, cols, start, goals")
            for key in ("rows", "cols", "start", "goals")
            if key not in data
        ]
    return problems


def _maze_from_data(data: dict[str, Any], lines: dict[str, int], nodes: dict[str, Any]) -> Maze:
    problems = key_problems(data, lines)
    if problems:
        raise problems[0]
    fields, field_problems = read_fields(data, nodes)
    if field_problems:
        raise field_problems[0]
    if "map" in data:
        first_row_line = _first_map_row_line(nodes["map"])
        return maze_from_map(data["map"], first_row_line, fields["cell_size_m"], fields["name"])
    return Maze(
        rows=fields["rows"],
        cols=fields["cols"],
        start=fields["start"],
        goals=fields["goals"],
        obstacles=fields["obstacles"],
        cell_size_m=fields["cell_size_m"],
        name=fields["name"],
    )


def _first_map_row_line(node: Any) -> int:
    if isinstance(node, yaml.ScalarNode):
        block = node.style in ("|", ">")
        return int(node.start_mark.line) + (2 if block else 1)
    return int(node.start_mark.line) + 1


def maze_to_yaml(maze: Maze, comment: str = "") -> str:
    """YAML text in the map notation; `comment` lines go on top with '# '."""
    head = "".join(f"# {line}\n" if line else "#\n" for line in comment.splitlines())
    body = {"name": maze.name, "cell_size_m": maze.cell_size_m}
    text = yaml.safe_dump(body, sort_keys=False)
    text += "map: |\n" + "".join(f"  {row}\n" for row in maze_to_map_rows(maze))
    return head + text


def save_maze(maze: Maze, path: str | os.PathLike[str], comment: str = "") -> None:
    """Write the maze to a YAML file in the map notation."""
    Path(path).write_text(maze_to_yaml(maze, comment), encoding="utf-8")


def _bundled_text() -> str:
    return "a path to a .yaml file or one of " + ", ".join(bundled_maze_names())
