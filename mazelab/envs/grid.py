"""`mazelab/Grid-v0`: the paper's deterministic grid maze as a Gymnasium env."""

from __future__ import annotations

import os
from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from mazelab.directions import Cell, Direction
from mazelab.errors import ConfigError
from mazelab.maze.graph import blocked_flags, move
from mazelab.maze.io import load_maze
from mazelab.maze.map_notation import maze_to_map_rows
from mazelab.maze.model import Maze

GOAL_REWARD = 100.0
Transition = tuple[float, int, float, bool]

_CELL_PX = 16
_COLOURS = {
    "free": (235, 235, 235),
    "smooth": (60, 60, 60),
    "rough": (120, 85, 50),
    "start": (170, 210, 255),
    "goal": (150, 230, 150),
    "agent": (220, 40, 40),
}


class GridEnv(gym.Env[np.int64, np.int64]):
    """A maze of cells; four deterministic moves; reward 100 on reaching a goal.

    A move into a wall or an obstacle leaves the agent in place (`info["bumped"]`) and costs
    `bump_penalty` (0 by default, as in the paper's plain learners). `max_steps` truncates an
    episode. `info` carries what the robot's IR would report: `blocked` (N, E, S, W), the
    `action_mask` (1 = free), and `next_states` (the state each action leads to).
    """

    # Gymnasium declares `metadata` as an instance attribute, so no ClassVar here.
    metadata: dict[str, Any] = {"render_modes": ["ansi", "rgb_array"], "render_fps": 4}  # noqa: RUF012

    def __init__(
        self,
        maze: Maze | str | os.PathLike[str] = "dyna-18x12",
        bump_penalty: float = 0.0,
        max_steps: int | None = None,
        render_mode: str | None = None,
    ) -> None:
        self.maze = maze if isinstance(maze, Maze) else load_maze(maze)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ConfigError("render_mode", repr(render_mode), allowed="ansi, rgb_array")
        if max_steps is not None and max_steps < 1:
            raise ConfigError("max_steps", f"{max_steps}", allowed="a positive integer or None")
        self.bump_penalty = float(bump_penalty)
        self.max_steps = max_steps
        self.render_mode = render_mode
        self.observation_space = spaces.Discrete(self.maze.n_cells)
        self.action_space = spaces.Discrete(len(Direction))
        self.P: dict[int, dict[int, list[Transition]]] = self._transition_table()
        self._cell: Cell = self.maze.start
        self._steps = 0
        self._last_action: Direction | None = None

    def _transition_table(self) -> dict[int, dict[int, list[Transition]]]:
        table: dict[int, dict[int, list[Transition]]] = {}
        for s in range(self.maze.n_cells):
            cell = self.maze.cell(s)
            table[s] = {}
            for d in Direction:
                if not self.maze.is_free(cell) or cell in self.maze.goal_cells:
                    table[s][int(d)] = [(1.0, s, 0.0, True)]
                    continue
                nxt, bumped = move(self.maze, cell, d)
                at_goal = nxt in self.maze.goal_cells
                reward = GOAL_REWARD if at_goal else (-self.bump_penalty if bumped else 0.0)
                table[s][int(d)] = [(1.0, self.maze.state(nxt), reward, at_goal)]
        return table

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.int64, dict[str, Any]]:
        """Put the agent on the start cell; the env itself draws no random numbers."""
        super().reset(seed=seed)
        self._cell = self.maze.start
        self._steps = 0
        self._last_action = None
        return np.int64(self.maze.state(self._cell)), self._info(bumped=False)

    def step(
        self, action: np.int64 | int
    ) -> tuple[np.int64, SupportsFloat, bool, bool, dict[str, Any]]:
        """One move in Direction order (0 N, 1 E, 2 S, 3 W)."""
        if not self.action_space.contains(np.int64(action)):
            raise ValueError(f"action {action!r} is not in Discrete(4)")
        direction = Direction(int(action))
        self._last_action = direction
        self._cell, bumped = move(self.maze, self._cell, direction)
        self._steps += 1
        terminated = self._cell in self.maze.goal_cells
        reward = GOAL_REWARD if terminated else (-self.bump_penalty if bumped else 0.0)
        truncated = not terminated and self.max_steps is not None and self._steps >= self.max_steps
        obs = np.int64(self.maze.state(self._cell))
        return obs, reward, terminated, truncated, self._info(bumped=bumped)

    def _info(self, bumped: bool) -> dict[str, Any]:
        blocked = blocked_flags(self.maze, self._cell)
        next_states = tuple(self.maze.state(move(self.maze, self._cell, d)[0]) for d in Direction)
        return {
            "cell": self._cell,
            "bumped": bumped,
            "blocked": blocked,
            "action_mask": np.array([0 if b else 1 for b in blocked], dtype=np.int8),
            "next_states": next_states,
        }

    def render(self) -> str | np.ndarray | None:
        """`ansi`: the text map with 'A' for the agent; `rgb_array`: an image, 16 px a cell."""
        if self.render_mode == "ansi":
            rows = [list(r) for r in maze_to_map_rows(self.maze)]
            rows[self._cell[0]][self._cell[1]] = "A"
            return "\n".join("".join(r) for r in rows) + "\n"
        if self.render_mode == "rgb_array":
            return self._rgb()
        return None

    def _rgb(self) -> np.ndarray:
        image = np.zeros((self.maze.rows * _CELL_PX, self.maze.cols * _CELL_PX, 3), np.uint8)
        for r in range(self.maze.rows):
            for c in range(self.maze.cols):
                cell = (r, c)
                surface = self.maze.surface_at(cell)
                key: str
                if surface is not None:
                    key = surface
                elif cell == self.maze.start:
                    key = "start"
                elif cell in self.maze.goal_cells:
                    key = "goal"
                else:
                    key = "free"
                y, x = r * _CELL_PX, c * _CELL_PX
                image[y : y + _CELL_PX, x : x + _CELL_PX] = _COLOURS[key]
                image[y, x : x + _CELL_PX] = 200
                image[y : y + _CELL_PX, x] = 200
        r, c = self._cell
        q = _CELL_PX // 4
        y, x = r * _CELL_PX, c * _CELL_PX
        image[y + q : y + _CELL_PX - q, x + q : x + _CELL_PX - q] = _COLOURS["agent"]
        return image
