"""A lean tabular view of the grid maze for fast simulation (same transitions as Grid-v0)."""

from __future__ import annotations

from typing import Any

import numpy as np

from mazelab.directions import Direction
from mazelab.envs.grid import GOAL_REWARD
from mazelab.maze.graph import blocked_flags, move
from mazelab.maze.model import Maze


class FastGrid:
    """The grid maze as lookup tables: step() is a few list reads, info dicts are prebuilt.

    It follows `mazelab/Grid-v0` exactly (a test compares them); the info dicts are shared
    and must not be modified by callers.
    """

    def __init__(self, maze: Maze, bump_penalty: float = 0.0) -> None:
        self.maze = maze
        self.n_states = maze.n_cells
        self.n_actions = len(Direction)
        self.start = maze.state(maze.start)
        self.next_state: list[list[int]] = []
        self.reward: list[list[float]] = []
        self.terminal: list[list[bool]] = []
        self.bumped: list[list[bool]] = []
        self._info_moved: list[dict[str, Any]] = []
        self._info_bumped: list[dict[str, Any]] = []
        for s in range(self.n_states):
            cell = maze.cell(s)
            nexts, rewards, terminals, bumps = [], [], [], []
            for d in Direction:
                nxt, bumped = move(maze, cell, d)
                at_goal = nxt in maze.goal_cells
                nexts.append(maze.state(nxt))
                rewards.append(GOAL_REWARD if at_goal else (-bump_penalty if bumped else 0.0))
                terminals.append(at_goal)
                bumps.append(bumped)
            self.next_state.append(nexts)
            self.reward.append(rewards)
            self.terminal.append(terminals)
            self.bumped.append(bumps)
            blocked = blocked_flags(maze, cell) if maze.is_free(cell) else (True,) * 4
            base = {
                "cell": cell,
                "blocked": blocked,
                "action_mask": np.array([0 if b else 1 for b in blocked], dtype=np.int8),
                "next_states": tuple(nexts),
            }
            self._info_moved.append({**base, "bumped": False})
            self._info_bumped.append({**base, "bumped": True})

    def reset(self) -> tuple[int, dict[str, Any]]:
        """Back to the start cell."""
        return self.start, self._info_moved[self.start]

    def step(self, state: int, action: int) -> tuple[int, float, bool, dict[str, Any]]:
        """(next state, reward, terminated, info) of one move from `state`."""
        nxt = self.next_state[state][action]
        if self.bumped[state][action]:
            return nxt, self.reward[state][action], False, self._info_bumped[nxt]
        return nxt, self.reward[state][action], self.terminal[state][action], self._info_moved[nxt]

    def succeeded(self, reward: float, terminated: bool) -> bool:
        """Every termination is a goal reached."""
        return terminated
