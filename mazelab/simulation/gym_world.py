"""Drive any Gymnasium env with discrete spaces through the training loop."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np

SuccessTest = Callable[[float, bool], bool]


class GymWorld:
    """A `World` over a Gymnasium env with Discrete observation and action spaces.

    Truncation ends an attempt (`info["truncated"]`). `success(reward, terminated)` decides
    which terminations count as a found path (default: every termination; FrozenLake wants
    `reward > 0`). With `transition_info` and a toy-text `P` table, info also carries
    `next_states` and `blocked` (an action that leaves the state unchanged), which the
    environmental-information wrapper needs.
    """

    def __init__(
        self,
        env: gym.Env[Any, Any],
        *,
        seed: int = 0,
        success: SuccessTest | None = None,
        transition_info: bool = False,
    ) -> None:
        if not isinstance(env.observation_space, gym.spaces.Discrete) or not isinstance(
            env.action_space, gym.spaces.Discrete
        ):
            raise ValueError("GymWorld needs Discrete observation and action spaces")
        self.env = env
        self.n_states = int(env.observation_space.n)
        self.n_actions = int(env.action_space.n)
        self._seed: int | None = seed
        self._success = success
        self._table: dict[int, dict[int, list[tuple[float, int, float, bool]]]] | None = None
        if transition_info:
            self._table = getattr(env.unwrapped, "P", None)
            if self._table is None:
                raise ValueError("transition_info needs an env with a toy-text P table")

    def _info(self, state: int, info: dict[str, Any], truncated: bool) -> dict[str, Any]:
        out = {"bumped": False, **info, "truncated": truncated}
        if self._table is not None:
            nexts = tuple(
                int(max(self._table[state][a], key=lambda t: t[0])[1])
                for a in range(self.n_actions)
            )
            out["next_states"] = nexts
            out["blocked"] = tuple(n == state for n in nexts)
        return out

    def reset(self) -> tuple[int, dict[str, Any]]:
        """Reset the env (seeded on the first call only)."""
        obs, info = self.env.reset(seed=self._seed)
        self._seed = None
        state = int(obs)
        return state, self._info(state, info, truncated=False)

    def step(self, state: int, action: int) -> tuple[int, float, bool, dict[str, Any]]:
        """One env step as (next state, reward, terminated, info)."""
        obs, reward, terminated, truncated, info = self.env.step(np.int64(action))
        nxt = int(obs)
        out = self._info(nxt, info, truncated=bool(truncated))
        out["bumped"] = bool(out.get("bumped", False))
        return nxt, float(reward), bool(terminated), out

    def succeeded(self, reward: float, terminated: bool) -> bool:
        """Whether a termination counts as a found path."""
        if self._success is None:
            return terminated
        return self._success(reward, terminated)
