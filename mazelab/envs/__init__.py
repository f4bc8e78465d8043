"""Gymnasium environments; importing `mazelab` registers them.

Owns `mazelab/Grid-v0` (`grid`: the maze as a toy-text env with a precomputed transition table,
ansi and rgb_array renders) and the registration of `mazelab/Twin-v0`, whose entry point lives in
`twin/` and is imported by Gymnasium only when the twin env is made. Imports gymnasium, numpy
and `mazelab.maze`.
"""

from __future__ import annotations

import gymnasium as gym

GRID_ID = "mazelab/Grid-v0"
TWIN_ID = "mazelab/Twin-v0"


def register_envs() -> None:
    """Register the mazelab envs with Gymnasium (idempotent)."""
    if GRID_ID not in gym.registry:
        gym.register(id=GRID_ID, entry_point="mazelab.envs.grid:GridEnv")
    if TWIN_ID not in gym.registry:
        gym.register(id=TWIN_ID, entry_point="twin.env:TwinEnv")
