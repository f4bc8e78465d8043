"""What a learner is told of the robot's surroundings in a cell (environmental information,
paper §2.4): the directions the IR, and the run so far, call blocked, and the state each
direction leads to."""

from __future__ import annotations

from typing import Any

from mazelab.directions import Cell, Direction
from mazelab.interface.state import LoopState
from mazelab.link.results import Readings
from mazelab.maze.model import Maze


def blocked_ways(cell: Cell, readings: Readings, state: LoopState) -> tuple[bool, ...]:
    """N, E, S, W from `cell`: blocked by the IR's `readings` (turned by the loop's heading
    offset), or found blocked by a learning step of the run so far (a rough cube the IR
    missed)."""
    blocked: tuple[bool, ...] = readings.blocked(state.heading_offset)
    known = state.known_blocked.get(cell)
    if known:
        blocked = tuple(b or d in known for d, b in enumerate(blocked))
    return blocked


class Surroundings:
    """The learner's view of a cell, from the IR's readings (turned by the loop's heading
    offset) and the ways the run has found blocked."""

    def __init__(self, maze: Maze) -> None:
        self.maze = maze
        self._next_states: dict[Cell, tuple[int, ...]] = {}  # per cell, N E S W (the maze is fixed)

    def info(
        self, cell: Cell, readings: Readings, bumped: bool, state: LoopState
    ) -> dict[str, Any]:
        """The learner's `info` for `cell`: `blocked` (N, E, S, W), `next_states` and
        whether the move into it `bumped`."""
        next_states = self._next_states.get(cell)
        if next_states is None:
            here = self.maze.state(cell)
            next_states = self._next_states[cell] = tuple(
                self.maze.state(d.step(cell)) if self.maze.in_bounds(d.step(cell)) else here
                for d in Direction
            )
        return {
            "blocked": blocked_ways(cell, readings, state),
            "next_states": next_states,
            "bumped": bumped,
        }
