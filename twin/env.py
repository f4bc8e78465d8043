"""`mazelab/Twin-v0`: one step is one firmware move of the PyBullet twin."""

from __future__ import annotations

import dataclasses
import os
from dataclasses import asdict
from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from mazelab.directions import Direction
from mazelab.envs.grid import GOAL_REWARD
from mazelab.errors import ConfigError
from mazelab.link.results import MoveOutcome, Readings
from mazelab.maze.io import load_maze
from mazelab.maze.model import Maze, Surface
from mazelab.seeding import make_rng
from mazelab.vision.camera_profile import load_camera_profile
from twin.core_firmware import CoreFirmware
from twin.world import TwinConfig, TwinWorld


def readings_dict(readings: Readings) -> dict[str, Any]:
    """Readings as plain Python values (heading as its letter)."""
    data = asdict(readings)
    data["heading"] = readings.heading.name
    return data


class TwinEnv(gym.Env[np.int64, np.int64]):
    """The maze on the twin: the observation is the cell under the robot's true centre.

    An action is a MOVE in Direction order; the firmware turns, checks its IR, drives one
    cell by counting tape lines, and may end blocked (IR), bumped (touch) or timed out.
    `info` has the outcome, the readings, the true pose, `blocked` as the IR sees it
    (N, E, S, W), `next_states` and `bumped` (blocked or bumped).

    Args:
        maze: a Maze, a bundled maze's name or a maze YAML file.
        seed: seeds every noise stream of the twin and the firmware's boot id.
        noise_scale: scales every sensor and servo noise (0 turns them off).
        roughness_scale: scales how much a rough obstacle surface scatters the IR.
        surface: gives every obstacle this surface (`smooth` or `rough`), else the maze's.
        drift: the servos' speed-gain difference (0.01 = 1%: the robot arcs).
        line_miss: the chance a tape crossing goes unseen (the robot loses count of cells).
        bump_penalty: a move the IR or the bumper refused earns −bump_penalty (0: none).
        max_steps: truncate an episode after this many moves (None: never).
        camera_profile: the overhead camera's mounting and flaws (`render()`): a bundled
            profile (`ideal`, `webcam`, `poor`) or a .yaml file.
        camera_width, camera_height: its frame [px], if not the profile's (512 × 480).
        gui: show PyBullet's window instead of running headless.
        render_mode: None or "rgb_array" (the overhead camera's frame).
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 2}  # noqa: RUF012

    def __init__(
        self,
        maze: Maze | str | os.PathLike[str] = "lab-15x15",
        *,
        seed: int = 0,
        noise_scale: float = 1.0,
        roughness_scale: float = 1.0,
        surface: Surface | None = None,
        drift: float = 0.0,
        line_miss: float = 0.0,
        bump_penalty: float = 0.0,
        max_steps: int | None = None,
        camera_profile: str | os.PathLike[str] = "ideal",
        camera_width: int | None = None,
        camera_height: int | None = None,
        gui: bool = False,
        render_mode: str | None = None,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ConfigError("render_mode", repr(render_mode), allowed="rgb_array")
        self.maze = maze if isinstance(maze, Maze) else load_maze(maze)
        camera = load_camera_profile(camera_profile)
        camera = dataclasses.replace(
            camera, width_px=camera_width or camera.width_px,
            height_px=camera_height or camera.height_px,
        )  # fmt: skip
        self.config = TwinConfig(
            seed=seed, noise_scale=noise_scale, roughness_scale=roughness_scale, surface=surface,
            drift=drift, line_miss=line_miss, gui=gui, camera=camera,
        )  # fmt: skip
        self.world = TwinWorld(self.maze, self.config)
        self.firmware = CoreFirmware(self.world, make_rng(seed, "twin/boot"))
        self.bump_penalty = float(bump_penalty)
        self.max_steps = max_steps
        self.render_mode = render_mode
        self.observation_space = spaces.Discrete(self.maze.n_cells)
        self.action_space = spaces.Discrete(len(Direction))
        self._steps = 0
        self._readings: Readings | None = None

    def _observation(self) -> np.int64:
        cell = self.world.true_cell() or self.maze.start
        return np.int64(self.maze.state(cell))

    def _info(self, outcome: MoveOutcome | None, readings: Readings) -> dict[str, Any]:
        cell = self.world.true_cell() or self.maze.start
        next_states = tuple(
            self.maze.state(d.step(cell))
            if self.maze.in_bounds(d.step(cell))
            else self.maze.state(cell)
            for d in Direction
        )
        blocked = tuple(
            b or n == self.maze.state(cell)
            for b, n in zip(readings.blocked(), next_states, strict=True)
        )
        return {
            "cell": cell,
            "outcome": None if outcome is None else outcome.name,
            "bumped": outcome in (MoveOutcome.BLOCKED, MoveOutcome.BUMPED),
            "readings": readings_dict(readings),
            "blocked": blocked,
            "action_mask": np.array([0 if b else 1 for b in blocked], dtype=np.int8),
            "next_states": next_states,
            "true_pose": tuple(float(v) for v in self.world.true_pose()),
            "sim_time_s": self.world.clock.now_s,
        }

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.int64, dict[str, Any]]:
        """The robot back on the start cell facing north; `seed` re-seeds every noise stream."""
        super().reset(seed=seed)
        self.world.reset(seed)
        self.firmware = CoreFirmware(
            self.world, make_rng(self.config.seed if seed is None else seed, "twin/boot")
        )
        self._steps = 0
        self._readings = self.firmware.sense()
        return self._observation(), self._info(None, self._readings)

    def step(
        self, action: np.int64 | int
    ) -> tuple[np.int64, SupportsFloat, bool, bool, dict[str, Any]]:
        """One firmware MOVE (0 N, 1 E, 2 S, 3 W)."""
        if not self.action_space.contains(np.int64(action)):
            raise ValueError(f"action {action!r} is not in Discrete(4)")
        result = self.firmware.move(Direction(int(action)))
        self._readings = result.readings
        self._steps += 1
        info = self._info(result.outcome, result.readings)
        terminated = info["cell"] in self.maze.goal_cells
        reward = GOAL_REWARD if terminated else (-self.bump_penalty if info["bumped"] else 0.0)
        truncated = not terminated and self.max_steps is not None and self._steps >= self.max_steps
        return self._observation(), reward, terminated, truncated, info

    def render(self) -> np.ndarray | None:
        """The overhead camera's frame as an RGB image."""
        if self.render_mode != "rgb_array":
            return None
        frame = self.world.camera_frame()
        return np.repeat(frame[:, :, None], 3, axis=2)

    def close(self) -> None:
        """Release the PyBullet client."""
        self.world.close()
