"""Independent reference implementations used as test oracles."""

from __future__ import annotations

import numpy as np

from mazelab.envs.grid import GridEnv

Transition = tuple[int, int, float, int, bool]


def full_table_peng(
    stream: list[list[Transition]],
    n_states: int,
    n_actions: int,
    *,
    alpha: float,
    gamma: float,
    lam: float,
    replacing: bool = False,
) -> np.ndarray:
    """Peng & Williams Q(λ) with a full trace table over every pair (no history list).

    `stream` is a list of trials, each a list of (s, a, r, s', terminated).
    """
    q = np.zeros((n_states, n_actions))
    phi = gamma * lam
    for trial in stream:
        traces = np.zeros_like(q)
        for s, a, r, s2, terminated in trial:
            target = r if terminated else r + gamma * q[s2].max()
            e_prime = target - q[s, a]
            e = target - q[s].max()
            traces *= phi
            q += alpha * e * traces
            q[s, a] += alpha * e_prime
            if replacing:
                traces[s, :] = 0.0
                traces[s, a] = 1.0
            else:
                traces[s, a] += 1.0
    return q


def q_star(env: GridEnv, gamma: float, sweeps: int = 2000) -> np.ndarray:
    """Q* by value iteration on the env's transition table (terminal value 0)."""
    n = env.maze.n_cells
    q = np.zeros((n, 4))
    for _ in range(sweeps):
        v = q.max(axis=1)
        new = np.empty_like(q)
        for s in range(n):
            for a in range(4):
                ((_, s2, r, terminated),) = env.P[s][a]
                new[s, a] = r + (0.0 if terminated else gamma * v[s2])
        if np.max(np.abs(new - q)) < 1e-13:
            return new
        q = new
    return q


def random_walk_stream(
    env: GridEnv, rng: np.random.Generator, trials: int, max_steps: int
) -> list[list[Transition]]:
    """Transitions of a uniform random policy, trial by trial, from the env's table."""
    stream = []
    start = env.maze.state(env.maze.start)
    for _ in range(trials):
        s = start
        trial: list[Transition] = []
        for _ in range(max_steps):
            a = int(rng.integers(4))
            ((_, s2, r, terminated),) = env.P[s][a]
            trial.append((s, a, float(r), int(s2), bool(terminated)))
            s = s2
            if terminated:
                break
        stream.append(trial)
    return stream


def full_table_watkins(
    episodes: list[list[tuple[int, int, float, int, bool, bool]]],
    n_states: int,
    n_actions: int,
    *,
    alpha: float,
    gamma: float,
    lam: float,
    replacing: bool = False,
) -> np.ndarray:
    """Watkins's Q(λ) (Sutton & Barto §12.10) with a full trace table.

    Each step is (s, a, r, s', terminated, next_is_greedy): whether the action taken in s'
    was greedy decides between decaying and cutting the traces.
    """
    q = np.zeros((n_states, n_actions))
    for episode in episodes:
        traces = np.zeros_like(q)
        for s, a, r, s2, terminated, next_is_greedy in episode:
            target = r if terminated else r + gamma * q[s2].max()
            delta = target - q[s, a]
            if replacing:
                traces[s, :] = 0.0
                traces[s, a] = 1.0
            else:
                traces[s, a] += 1.0
            q += alpha * delta * traces
            traces = traces * gamma * lam if next_is_greedy else np.zeros_like(q)
    return q
