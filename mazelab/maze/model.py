"""The maze model: a frozen grid of cells with a start, goal cells and surfaced obstacles."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import Literal, get_args

from mazelab.directions import Cell, Direction
from mazelab.errors import MazeError

Surface = Literal["smooth", "rough"]
SURFACES: tuple[Surface, ...] = get_args(Surface)
INCH_M = 0.0254
DEFAULT_CELL_SIZE_M = 6 * INCH_M
MAX_SIDE_CELLS = 200


@dataclass(frozen=True)
class Obstacle:
    """A cube filling one cell; `surface` decides how its sides reflect IR."""

    cell: Cell
    surface: Surface = "smooth"


@dataclass(frozen=True)
class Maze:
    """A rows × cols grid; row 0 is the north edge, col 0 the west edge.

    Validated at construction: every cell in range, the start free, at least one goal,
    every goal free and reachable from the start.
    """

    rows: int
    cols: int
    start: Cell
    goals: tuple[Cell, ...]
    obstacles: tuple[Obstacle, ...] = ()
    cell_size_m: float = DEFAULT_CELL_SIZE_M
    name: str = ""
    _obstacle_map: Mapping[Cell, Surface] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        check_side("rows", self.rows)
        check_side("cols", self.cols)
        if not isinstance(self.cell_size_m, int | float) or isinstance(self.cell_size_m, bool):
            raise MazeError("cell_size_m", f"expected a number, got {self.cell_size_m!r}")
        if not 0.01 <= float(self.cell_size_m) <= 2.0:
            raise MazeError(
                "cell_size_m", f"{self.cell_size_m} m is out of range", allowed="0.01 to 2.0 m"
            )
        object.__setattr__(self, "cell_size_m", float(self.cell_size_m))
        object.__setattr__(self, "start", self._checked_cell("start", self.start))
        goals = tuple(sorted({self._checked_cell("goals", g) for g in self.goals}))
        if not goals:
            raise MazeError("goals", "the maze has no goal cell", allowed="at least one goal")
        object.__setattr__(self, "goals", goals)
        obstacle_map: dict[Cell, Surface] = {}
        for obstacle in self.obstacles:
            cell = self._checked_cell("obstacles", obstacle.cell)
            if obstacle.surface not in SURFACES:
                raise MazeError(
                    "obstacles",
                    f"obstacle at {cell} has surface {obstacle.surface!r}",
                    allowed=", ".join(SURFACES),
                )
            obstacle_map[cell] = obstacle.surface
        ordered = tuple(Obstacle(c, obstacle_map[c]) for c in sorted(obstacle_map))
        object.__setattr__(self, "obstacles", ordered)
        object.__setattr__(self, "_obstacle_map", obstacle_map)
        if self.start in obstacle_map:
            raise MazeError("start", f"start {self.start} lies on an obstacle")
        for goal in goals:
            if goal in obstacle_map:
                raise MazeError("goals", f"goal {goal} lies on an obstacle")
        if not self._start_reaches_a_goal():
            raise MazeError("goals", f"no goal is reachable from the start {self.start}")

    def _checked_cell(self, field_name: str, cell: object) -> Cell:
        if (
            not isinstance(cell, tuple | list)
            or len(cell) != 2
            or not all(isinstance(v, int) and not isinstance(v, bool) for v in cell)
        ):
            raise MazeError(field_name, f"expected a [row, col] pair of integers, got {cell!r}")
        row, col = int(cell[0]), int(cell[1])
        if not (0 <= row < self.rows and 0 <= col < self.cols):
            raise MazeError(
                field_name,
                f"cell {[row, col]} is outside the {self.rows}x{self.cols} maze",
                allowed=f"row 0..{self.rows - 1}, col 0..{self.cols - 1}",
            )
        return (row, col)

    def _start_reaches_a_goal(self) -> bool:
        goals = set(self.goals)
        seen = {self.start}
        frontier = [self.start]
        while frontier:
            cell = frontier.pop()
            if cell in goals:
                return True
            for _, nxt in self.free_neighbours(cell):
                if nxt not in seen:
                    seen.add(nxt)
                    frontier.append(nxt)
        return False

    @cached_property
    def obstacle_cells(self) -> frozenset[Cell]:
        """The cells covered by an obstacle."""
        return frozenset(self._obstacle_map)

    @cached_property
    def goal_cells(self) -> frozenset[Cell]:
        """The goal cells as a set."""
        return frozenset(self.goals)

    @property
    def n_cells(self) -> int:
        """rows × cols, the size of the state space."""
        return self.rows * self.cols

    @property
    def width_m(self) -> float:
        """East-west extent of the grid [m]."""
        return self.cols * self.cell_size_m

    @property
    def height_m(self) -> float:
        """North-south extent of the grid [m]."""
        return self.rows * self.cell_size_m

    def surface_at(self, cell: Cell) -> Surface | None:
        """The obstacle surface at a cell, or None where the cell is free."""
        return self._obstacle_map.get(cell)

    def in_bounds(self, cell: Cell) -> bool:
        """Whether the cell lies inside the grid."""
        return 0 <= cell[0] < self.rows and 0 <= cell[1] < self.cols

    def is_free(self, cell: Cell) -> bool:
        """Inside the grid and not covered by an obstacle."""
        return self.in_bounds(cell) and cell not in self._obstacle_map

    def free_neighbours(self, cell: Cell) -> list[tuple[Direction, Cell]]:
        """The free 4-neighbours of a cell, in Direction order."""
        return [(d, d.step(cell)) for d in Direction if self.is_free(d.step(cell))]

    def state(self, cell: Cell) -> int:
        """The flat state index row * cols + col."""
        return cell[0] * self.cols + cell[1]

    def cell(self, state: int) -> Cell:
        """The cell of a flat state index."""
        return divmod(int(state), self.cols)

    def cell_centre_m(self, cell: Cell) -> tuple[float, float]:
        """World (x east, y north) of a cell centre [m]; the grid is centred on the origin."""
        x = (cell[1] + 0.5) * self.cell_size_m - self.width_m / 2
        y = self.height_m / 2 - (cell[0] + 0.5) * self.cell_size_m
        return (x, y)

    def cell_at_m(self, x_m: float, y_m: float) -> Cell | None:
        """The cell containing a world point, or None outside the grid."""
        col = int((x_m + self.width_m / 2) // self.cell_size_m)
        row = int((self.height_m / 2 - y_m) // self.cell_size_m)
        cell = (row, col)
        return cell if self.in_bounds(cell) else None

    def with_surfaces(self, surface: Surface) -> Maze:
        """The same maze with every obstacle given one surface."""
        return self.replace_obstacles(Obstacle(o.cell, surface) for o in self.obstacles)

    def replace_obstacles(self, obstacles: Iterable[Obstacle]) -> Maze:
        """The same maze with another obstacle set."""
        return Maze(
            rows=self.rows,
            cols=self.cols,
            start=self.start,
            goals=self.goals,
            obstacles=tuple(obstacles),
            cell_size_m=self.cell_size_m,
            name=self.name,
        )


def check_side(field_name: str, value: object) -> int:
    """A maze's number of rows or columns: an integer 1..MAX_SIDE_CELLS, or a problem."""
    if not isinstance(value, int) or isinstance(value, bool):
        raise MazeError(field_name, f"expected an integer, got {value!r}")
    if not 1 <= value <= MAX_SIDE_CELLS:
        raise MazeError(field_name, f"{value} is out of range", allowed=f"1..{MAX_SIDE_CELLS}")
    return value
