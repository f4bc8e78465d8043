"""What a run leaves behind besides its logs: the greedy path and three plots."""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.ticker import MaxNLocator

from learners.base import Learner
from mazelab.directions import Cell, Direction
from mazelab.interface.phases import PHASES
from mazelab.interface.state import LoopState
from mazelab.maze.graph import shortest_path
from mazelab.maze.model import Maze
from mazelab.plots import readable_log_y
from mazelab.runs.summary import RunSummary

CUBE_COLOURS = {"smooth": (0.2, 0.2, 0.2), "rough": (0.54, 0.416, 0.275)}  # path.png: cubes
ENTERED = (0.875, 0.918, 0.969)  # and the cells the robot entered (the rest are white)


def final_path(learner: Learner, maze: Maze, state: LoopState) -> list[Cell] | None:
    """The shortest of the learner's greedy paths from the start over the cells the run
    entered; None when every greedy choice loops or leaves what the run has seen.

    Where several actions tie for the best value each is a greedy choice (the learner breaks
    ties at random), so the path is a BFS over tied best actions. Learners with environmental
    information choose only among moves into cells known to be free, as on the robot.
    """
    masked = learner.uses_environment_info
    previous: dict[Cell, Cell] = {}
    queue = deque([maze.start])
    reached = {maze.start}
    while queue:
        cell = queue.popleft()
        if cell in maze.goal_cells:
            path = [cell]
            while path[-1] != maze.start:
                path.append(previous[path[-1]])
            return path[::-1]
        for nxt in _greedy_successors(learner.row(maze.state(cell)), cell, state, masked):
            if nxt not in reached:
                reached.add(nxt)
                previous[nxt] = cell
                queue.append(nxt)
    return None


def _greedy_successors(
    row: Sequence[float], cell: Cell, state: LoopState, masked: bool
) -> list[Cell]:
    """Cells the tied best actions of `row` lead to (moves into unentered cells lead nowhere)."""
    actions = list(range(len(Direction)))
    if masked:
        actions = [a for a in actions if Direction(a).step(cell) in state.known_free] or actions
    best = max(float(row[a]) for a in actions)
    tol = 1e-9 * max(1.0, abs(best))
    steps = (Direction(a).step(cell) for a in actions if float(row[a]) >= best - tol)
    return [nxt for nxt in steps if nxt in state.known_free]


def write_plots(
    folder: Path, maze: Maze, summary: RunSummary, state: LoopState, learner: Learner
) -> list[Path]:
    """actions.png (actions per trial, paper Figs. 7–12), path.png (what was learned),
    timing.png (Fig. 6)."""
    return [
        _actions(folder, summary),
        _path(folder, maze, summary, state, learner),
        _timing(folder, summary),
    ]


def greedy_arrows(learner: Learner, maze: Maze, state: LoopState) -> dict[Cell, Direction]:
    """The learner's best action in every cell the run entered (goals aside), as the robot
    would choose it (the environmental learners among moves into known-free cells)."""
    masked = learner.uses_environment_info
    arrows = {}
    for cell in sorted(state.known_free - set(maze.goal_cells)):
        row = learner.row(maze.state(cell))
        every = list(range(len(Direction)))
        known = [a for a in every if Direction(a).step(cell) in state.known_free]
        actions = (known or every) if masked else every
        arrows[cell] = Direction(max(actions, key=lambda a: float(row[a])))
    return arrows


def _actions(folder: Path, summary: RunSummary) -> Path:
    actions = summary["actions_per_trial"]
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    ax.plot(
        np.arange(1, len(actions) + 1),
        actions,
        marker="o",
        markersize=3,
        label="actions in the trial",
    )
    ax.axhline(
        summary["shortest_path"],
        color="grey",
        linestyle="--",
        linewidth=1,
        label=f"shortest path ({summary['shortest_path']})",
    )
    ax.set_xlabel("trial")
    ax.set_ylabel("actions (log scale)")
    readable_log_y(ax)
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_title(
        f"{summary['maze']}, {summary['learner']} ({summary['preset']}), {summary['backend']}",
        fontsize=10,
    )
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = folder / "actions.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _path(
    folder: Path, maze: Maze, summary: RunSummary, state: LoopState, learner: Learner
) -> Path:
    fig, ax = plt.subplots(figsize=(5.2, 5.2 * maze.rows / maze.cols + 0.4))
    ax.imshow(_cell_colours(maze, state), extent=(0, maze.cols, maze.rows, 0),
              interpolation="nearest")  # fmt: skip
    ax.vlines(range(maze.cols + 1), 0, maze.rows, colors="#bbbbbb", linewidth=0.5)
    ax.hlines(range(maze.rows + 1), 0, maze.cols, colors="#bbbbbb", linewidth=0.5)
    _draw_paths(ax, maze, summary, greedy_arrows(learner, maze, state))
    sr, sc = maze.start
    ax.text(sc + 0.5, sr + 0.5, "S", ha="center", va="center", fontsize=9, weight="bold")
    for gr, gc in maze.goals:
        ax.text(gc + 0.5, gr + 0.5, "G", ha="center", va="center", fontsize=9, weight="bold")
    ax.set_xlim(0, maze.cols)
    ax.set_ylim(maze.rows, 0)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    title = "no greedy path (it loops)" if summary["final_path"] is None else "final greedy path"
    ax.set_title(
        f"{summary['maze']}: {title}\narrows: the learner's best move; blue: cells the robot "
        "entered, white: never",
        fontsize=8,
    )
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    path = folder / "path.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _cell_colours(maze: Maze, state: LoopState) -> np.ndarray:
    """path.png's cells as one image (not a patch a cell: 3 s): cubes by surface, the cells
    the robot entered, white for the rest."""
    colours = np.ones((maze.rows, maze.cols, 3))
    for r in range(maze.rows):
        for c in range(maze.cols):
            surface = maze.surface_at((r, c))
            if surface is not None:
                colours[r, c] = CUBE_COLOURS[surface]
            elif (r, c) in state.known_free:
                colours[r, c] = ENTERED
    return colours


def _draw_paths(
    ax: Any, maze: Maze, summary: RunSummary, best_moves: dict[Cell, Direction]
) -> None:
    """A shortest path, the learner's best move in each entered cell and its greedy path."""
    optimal = shortest_path(maze)
    ax.plot(
        [c + 0.5 for _, c in optimal],
        [r + 0.5 for r, _ in optimal],
        color="#7fbf7f",
        linewidth=3,
        alpha=0.6,
        label=f"a shortest path ({len(optimal) - 1})",
    )
    arrows = [(cell, direction.delta) for cell, direction in best_moves.items()]
    if arrows:  # one quiver, not an annotation an arrow
        ax.quiver(
            [c + 0.5 - 0.2 * dc for (_, c), (_, dc) in arrows],
            [r + 0.5 - 0.2 * dr for (r, _), (dr, _) in arrows],
            [0.5 * dc for _, (_, dc) in arrows],
            [0.5 * dr for _, (dr, _) in arrows],
            angles="xy", scale_units="xy", scale=1, color="#5a6f8a", width=0.004,
            headwidth=4, headlength=4, headaxislength=3.5,
        )  # fmt: skip
    if summary["final_path"]:
        cells = summary["final_path"]
        ax.plot(
            [c + 0.5 for _, c in cells],
            [r + 0.5 for r, _ in cells],
            color="#d04040",
            linewidth=1.5,
            marker=".",
            label=f"learned greedy path ({len(cells) - 1})",
        )


def _timing(folder: Path, summary: RunSummary) -> Path:
    sim = summary["timing"]["sim_s_per_step"]
    wall = summary["timing"]["wall_s_per_step"]
    fig, axes = plt.subplots(1, 2, figsize=(8.4, 3.2))
    x = np.arange(len(PHASES))
    axes[0].bar(x, [sim[p] for p in PHASES], color="#4a7ab0")
    twin = summary.get("backend") == "twin"
    axes[0].set_title(
        "robot seconds per step (the twin's virtual clock)" if twin else "seconds per step",
        fontsize=9,
    )
    axes[1].bar(x, [1e3 * wall[p] for p in PHASES], color="#b0704a")
    axes[1].set_title(
        "wall milliseconds per step (simulating the robot included)"
        if twin
        else "host wall milliseconds per step",
        fontsize=9,
    )
    axes[0].set_ylabel("seconds", fontsize=8)
    axes[1].set_ylabel("milliseconds", fontsize=8)
    for ax in axes:
        ax.set_xticks(x, PHASES, rotation=30, ha="right", fontsize=8)
        ax.grid(True, axis="y", alpha=0.3)
    fig.suptitle("one step of the interface loop (paper Fig. 6)", fontsize=10)
    fig.tight_layout()
    path = folder / "timing.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
