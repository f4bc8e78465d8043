"""The one direction type shared by the grid env, the twin, the protocol and vision."""

from __future__ import annotations

import math
from enum import IntEnum

Cell = tuple[int, int]
"""A maze cell as (row, col); row 0 is the north edge, col 0 the west edge."""


class Direction(IntEnum):
    """Compass direction of a move; the integer value is the action index (N, E, S, W)."""

    N = 0
    E = 1
    S = 2
    W = 3

    @property
    def delta(self) -> Cell:
        """Change of (row, col) for one step in this direction."""
        return _DELTAS[self]

    @property
    def opposite(self) -> Direction:
        """The direction pointing back."""
        return Direction((self + 2) % 4)

    @property
    def yaw_rad(self) -> float:
        """Heading in the world frame [rad]: x east, y north, counter-clockwise from east."""
        return _YAWS_RAD[self]

    def turned(self, quarter_turns_clockwise: int) -> Direction:
        """The direction after the given number of clockwise quarter turns."""
        return Direction((self + quarter_turns_clockwise) % 4)

    def step(self, cell: Cell) -> Cell:
        """The neighbouring cell in this direction (may lie outside the maze)."""
        dr, dc = self.delta
        return (cell[0] + dr, cell[1] + dc)

    @classmethod
    def parse(cls, text: str) -> Direction:
        """Parse 'N', 'e', 'south', ... into a Direction; raises ValueError naming the choices."""
        key = text.strip().upper()
        for direction in cls:
            if key in (direction.name, _LONG_NAMES[direction]):
                return direction
        raise ValueError(f"unknown direction {text!r} (allowed: N, E, S, W)")

    @classmethod
    def between(cls, a: Cell, b: Cell) -> Direction:
        """The direction leading from cell a to its 4-neighbour b."""
        delta = (b[0] - a[0], b[1] - a[1])
        for direction in cls:
            if direction.delta == delta:
                return direction
        raise ValueError(f"cells {a} and {b} are not 4-neighbours")


_DELTAS: dict[Direction, Cell] = {
    Direction.N: (-1, 0),
    Direction.E: (0, 1),
    Direction.S: (1, 0),
    Direction.W: (0, -1),
}
_YAWS_RAD: dict[Direction, float] = {
    Direction.N: math.pi / 2,
    Direction.E: 0.0,
    Direction.S: -math.pi / 2,
    Direction.W: math.pi,
}
_LONG_NAMES: dict[Direction, str] = {
    Direction.N: "NORTH",
    Direction.E: "EAST",
    Direction.S: "SOUTH",
    Direction.W: "WEST",
}
