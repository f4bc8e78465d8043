"""`mazelab mazes list|show|validate`: look at and check maze files."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from mazelab.errors import EXIT_BAD_INPUT
from mazelab.maze.graph import shortest_path
from mazelab.maze.io import bundled_maze_names, load_maze, maze_problems
from mazelab.maze.map_notation import maze_to_map_rows
from mazelab.maze.model import Maze

SHOWN_PROBLEMS = 20  # validate prints this many problems, then how many more


def register(sub: Any) -> None:
    """Add the `mazes` command and its actions."""
    parser = sub.add_parser("mazes", help="list, show and validate mazes")
    actions = parser.add_subparsers(dest="action", required=True, parser_class=type(parser))
    p_list = actions.add_parser("list", help="the bundled mazes")
    p_list.set_defaults(handler=_list)
    p_show = actions.add_parser("show", help="print a maze with its shortest path")
    p_show.add_argument("maze", help="bundled name or path to a maze YAML")
    p_show.set_defaults(handler=_show)
    p_check = actions.add_parser(
        "validate", help="check maze files; exit 2 with every problem found, a line each"
    )
    p_check.add_argument(
        "files", nargs="+", metavar="FILE", help="paths to maze YAMLs (or bundled names)"
    )
    p_check.set_defaults(handler=_validate)


def describe(maze: Maze) -> str:
    """The map with the shortest path drawn as 'o', then size, obstacles and path length."""
    path = shortest_path(maze)
    rows = [list(r) for r in maze_to_map_rows(maze)]
    for r, c in path[1:-1]:
        rows[r][c] = "o"
    rough = sum(1 for o in maze.obstacles if o.surface == "rough")
    lines = ["".join(r) for r in rows]
    lines += [
        f"name: {maze.name}",
        f"size: {maze.rows} rows x {maze.cols} cols, cell {maze.cell_size_m * 100:.2f} cm",
        f"obstacles: {len(maze.obstacles)} ({len(maze.obstacles) - rough} smooth, {rough} rough)",
        f"start: {list(maze.start)}  goals: {[list(g) for g in maze.goals]}",
        f"shortest path: {len(path) - 1} moves",
    ]
    return "\n".join(lines)


def _list(args: argparse.Namespace) -> int:
    for name in bundled_maze_names():
        maze = load_maze(name)
        print(f"{name:14s} {maze.rows:3d}x{maze.cols:<3d} {len(maze.obstacles):3d} obstacles")
    return 0


def _show(args: argparse.Namespace) -> int:
    print(describe(load_maze(args.maze)))
    return 0


def _validate(args: argparse.Namespace) -> int:
    refused = 0
    for file in args.files:
        problems = maze_problems(file)
        refused += bool(problems)
        for problem in problems[:SHOWN_PROBLEMS]:
            print(f"mazelab: error: {problem}", file=sys.stderr)
        if len(problems) > SHOWN_PROBLEMS:
            more = len(problems) - SHOWN_PROBLEMS
            print(f"mazelab: error: and {more} more problems in {file}", file=sys.stderr)
        if not problems:
            maze = load_maze(file)
            print(f"{file}: ok ({maze.rows}x{maze.cols}, {len(maze.obstacles)} obstacles)")
    if refused and len(args.files) > 1:
        print(f"mazelab: error: {refused} of {len(args.files)} mazes refused", file=sys.stderr)
    return EXIT_BAD_INPUT if refused else 0
