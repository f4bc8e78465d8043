"""The map notation of a maze: one text row per maze row, a symbol per cell — read with
every problem found, and written back."""

from __future__ import annotations

from typing import Any

from mazelab.directions import Cell
from mazelab.errors import MazeError
from mazelab.maze.model import Maze, Obstacle, Surface

MAP_SYMBOLS = {
    ".": "free",
    "#": "smooth obstacle",
    "R": "rough obstacle",
    "S": "start",
    "G": "goal",
}
_SYMBOLS_TEXT = "'.' free, '#' obstacle, 'R' rough obstacle, 'S' start, 'G' goal"


def map_problems(raw: Any, first_line: int) -> list[MazeError]:
    """Every problem of a `map` field, in reading order: rows of the wrong width, unknown
    symbols, and then the count of start and goal cells."""
    try:
        rows_text = _map_rows(raw, first_line)
    except MazeError as exc:
        return [exc]
    return _scan_map(rows_text, first_line)[1]


def _scan_map(
    rows_text: list[str], first_line: int
) -> tuple[dict[str, list[Cell]], list[MazeError]]:
    """The cells of each symbol, and every problem found on the way."""
    cols = len(rows_text[0])
    symbols: dict[str, list[Cell]] = {symbol: [] for symbol in MAP_SYMBOLS}
    problems: list[MazeError] = []
    for r, row_text in enumerate(rows_text):
        line = first_line + r
        if len(row_text) != cols:
            problems.append(
                MazeError(
                    "map",
                    f"row {r} has {len(row_text)} columns, expected {cols} like row 0",
                    line=line,
                )
            )
        for c, symbol in enumerate(row_text):
            if symbol not in MAP_SYMBOLS:
                problems.append(
                    MazeError(
                        "map",
                        f"row {r} col {c} has symbol {symbol!r}",
                        allowed=_SYMBOLS_TEXT,
                        line=line,
                    )
                )
            else:
                symbols[symbol].append((r, c))
    starts, goals = symbols["S"], symbols["G"]
    if len(starts) != 1:
        found = "no start cell" if not starts else f"{len(starts)} start cells"
        problems.append(MazeError("map", found, allowed="exactly one 'S'", line=first_line))
    if not goals:
        problems.append(
            MazeError("map", "no goal cell", allowed="one or more 'G'", line=first_line)
        )
    return symbols, problems


def maze_from_map(raw: Any, first_line: int, cell_size_m: float, name: str) -> Maze:
    """The maze a `map` field (its first row on `first_line`) draws; its first problem is
    raised."""
    rows_text = _map_rows(raw, first_line)
    symbols, problems = _scan_map(rows_text, first_line)
    if problems:
        raise problems[0]
    obstacles = [Obstacle(c, "smooth") for c in symbols["#"]]
    obstacles += [Obstacle(c, "rough") for c in symbols["R"]]
    return Maze(
        rows=len(rows_text),
        cols=len(rows_text[0]),
        start=symbols["S"][0],
        goals=tuple(symbols["G"]),
        obstacles=tuple(obstacles),
        cell_size_m=cell_size_m,
        name=name,
    )


def _map_rows(raw: Any, first_line: int) -> list[str]:
    """The map's rows, stripped: from a block of text or a list of strings."""
    if isinstance(raw, str):
        rows_text = [r.strip() for r in raw.strip("\n").splitlines()]
    elif isinstance(raw, list) and all(isinstance(r, str) for r in raw):
        rows_text = [r.strip() for r in raw]
    else:
        raise MazeError(
            "map", "expected a block of text rows or a list of strings", line=first_line
        )
    if not rows_text or not rows_text[0]:
        raise MazeError("map", "the map is empty", line=first_line)
    return rows_text


def maze_to_map_rows(maze: Maze) -> list[str]:
    """The maze as text rows in the map notation."""
    symbols = {"smooth": "#", "rough": "R"}
    rows = []
    for r in range(maze.rows):
        chars = []
        for c in range(maze.cols):
            surface: Surface | None = maze.surface_at((r, c))
            if surface is not None:
                chars.append(symbols[surface])
            elif (r, c) == maze.start:
                chars.append("S")
            elif (r, c) in maze.goal_cells:
                chars.append("G")
            else:
                chars.append(".")
        rows.append("".join(chars))
    return rows
