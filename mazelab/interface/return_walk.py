"""The walk back to the start at a trial's end: descent on the distance to the start over the
cells the camera has seen the robot in, going round a move refused six times."""

from __future__ import annotations

from mazelab.directions import Cell
from mazelab.interface.correction import CorrectionError, Corrector, UnconfirmedCellError
from mazelab.interface.records import RecordKind
from mazelab.interface.routes import distance_over
from mazelab.link.results import MoveOutcome
from mazelab.maze.graph import descend
from mazelab.maze.model import Maze

REFUSALS_BEFORE_DETOUR = 6
MOVES_PER_CELL = 4  # the walk's moves, per cell of the maze, before it gives up


def walk_to_start(corrector: Corrector, maze: Maze) -> None:
    """Drive the robot from the corrector's cell to `maze.start`, a cell at a time, each move
    logged as a return and confirmed by the camera (a move that times out in the next cell
    got there: `Corrector.timed_out_in`); raises CorrectionError when no known way
    is left, or none got there in four moves a cell of the maze."""
    st = corrector.state
    corrector.bring_to(st.cell)
    failures: dict[tuple[Cell, int], int] = {}
    avoid: set[Cell] = set()
    limit = MOVES_PER_CELL * maze.n_cells
    shape = (maze.rows, maze.cols)
    walked: set[Cell] | None = None  # the cells the distance field was computed over
    while st.cell != maze.start and limit > 0:
        limit -= 1
        walkable = (st.known_free - avoid) | {st.cell, maze.start}
        if walkable != walked:  # a new cell seen, or one avoided: the field changes
            walked, dist = walkable, distance_over(walkable, maze.start, shape)
        direction = descend(dist, st.cell)
        if direction is None and avoid:  # the only ways back were refused: try them again
            avoid.clear()
            continue
        if direction is None:
            raise CorrectionError(f"no known way back from {list(st.cell)} to the start")
        result = corrector.drive(st.cell, direction, RecordKind.RETURN)
        st.return_moves += 1
        claimed = direction.step(st.cell)
        if result.outcome is MoveOutcome.MOVED or corrector.timed_out_in(result, claimed):
            try:
                corrector.bring_to(claimed)
                st.cell = claimed
                continue
            except UnconfirmedCellError:
                pass
        key = (st.cell, int(direction))  # refused: try again; after six go round the cell
        failures[key] = failures.get(key, 0) + 1
        if failures[key] >= REFUSALS_BEFORE_DETOUR:
            avoid.add(claimed)
        corrector.bring_to(st.cell)
    if st.cell != maze.start:
        raise CorrectionError(
            f"the robot was not brought back from {list(st.cell)} to the start in "
            f"{MOVES_PER_CELL * maze.n_cells} moves"
        )
