"""The fields of a maze file, each read on its own: what parses, and a problem for every field
(every goal, every obstacle) that does not, so that one look at a file can list them all."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

import yaml

from mazelab.directions import Cell
from mazelab.errors import MazeError
from mazelab.maze.model import DEFAULT_CELL_SIZE_M, INCH_M, SURFACES, Obstacle, check_side

T = TypeVar("T")


def read_fields(
    data: dict[str, Any], nodes: dict[str, Any]
) -> tuple[dict[str, Any], list[MazeError]]:
    """(values, problems) of a maze mapping's fields, in the order `load_maze` checks them:
    name, cell size, then — without a map — rows, cols, start, goals and obstacles. A field
    that is absent is left out of both (a missing key is `key_problems`'s to report); a bad
    goal or obstacle is named with its own line (from `nodes`, each key's YAML node)."""
    values: dict[str, Any] = {}
    problems: list[MazeError] = []

    def read(key: str, parse: Callable[[], Any]) -> None:
        try:
            values[key] = parse()
        except MazeError as exc:
            problems.append(exc)

    read("name", lambda: _name(data.get("name", "")))
    read("cell_size_m", lambda: _cell_size_m(data))
    if "map" in data:
        return values, problems
    if "rows" in data:
        read("rows", lambda: check_side("rows", data["rows"]))
    if "cols" in data:
        read("cols", lambda: check_side("cols", data["cols"]))
    if "start" in data:
        read("start", lambda: _pair("start", data["start"]))
    if "goals" in data:
        values["goals"] = _each(
            "goals", data["goals"], nodes, problems, lambda g: _pair("goals", g)
        )
    values["obstacles"] = _each("obstacles", data.get("obstacles", []), nodes, problems, _obstacle)
    return values, problems


def _pair(field_name: str, value: Any) -> Cell:
    """A [row, col] pair of integers, or a problem naming `field_name`."""
    if (
        not isinstance(value, list)
        or len(value) != 2
        or not all(isinstance(v, int) and not isinstance(v, bool) for v in value)
    ):
        raise MazeError(field_name, f"expected [row, col] integers, got {value!r}")
    return (value[0], value[1])


def _each(
    field_name: str,
    value: Any,
    nodes: dict[str, Any],
    problems: list[MazeError],
    parse: Callable[[Any], T],
) -> tuple[T, ...]:
    """Every item of a list field that parses; a problem (at the item's line) for each that
    does not, or one for the field when it is not a list."""
    if not isinstance(value, list):
        problems.append(MazeError(field_name, f"expected a list, got {value!r}"))
        return ()
    node = nodes.get(field_name)
    item_nodes = node.value if isinstance(node, yaml.SequenceNode) else []
    parsed = []
    for index, item in enumerate(value):
        try:
            parsed.append(parse(item))
        except MazeError as exc:
            line = item_nodes[index].start_mark.line + 1 if index < len(item_nodes) else None
            problems.append(MazeError(exc.field, exc.problem, allowed=exc.allowed, line=line))
    return tuple(parsed)


def _name(value: Any) -> str:
    if not isinstance(value, str):
        raise MazeError("name", f"expected a string, got {value!r}")
    return value


def _cell_size_m(data: dict[str, Any]) -> float:
    if "cell_size_m" in data and "cell_size_in" in data:
        raise MazeError("cell_size_in", "give cell_size_m or cell_size_in, not both")
    for key, scale in (("cell_size_m", 1.0), ("cell_size_in", INCH_M)):
        if key in data:
            value = data[key]
            if not isinstance(value, int | float) or isinstance(value, bool):
                raise MazeError(key, f"expected a number, got {value!r}")
            return float(value) * scale
    return DEFAULT_CELL_SIZE_M


def _obstacle(value: Any) -> Obstacle:
    if isinstance(value, list):
        return Obstacle(_pair("obstacles", value))
    if isinstance(value, dict):
        extra = sorted(set(value) - {"cell", "surface"})
        if extra:
            raise MazeError("obstacles", f"unknown key {extra[0]!r}", allowed="cell, surface")
        surface = value.get("surface", "smooth")
        if surface not in SURFACES:
            raise MazeError("obstacles", f"surface {surface!r}", allowed=", ".join(SURFACES))
        return Obstacle(_pair("obstacles", value.get("cell")), surface)
    raise MazeError("obstacles", f"expected [row, col] or {{cell, surface}}, got {value!r}")
