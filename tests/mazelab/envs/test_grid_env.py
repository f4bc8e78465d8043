"""`mazelab/Grid-v0`: transitions, info, rendering and Gymnasium's env checker."""

from __future__ import annotations

import itertools

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import mazelab  # noqa: F401  (registers the envs)
from mazelab.directions import Direction
from mazelab.envs.grid import GOAL_REWARD, GridEnv
from mazelab.maze.graph import shortest_path
from mazelab.maze.io import bundled_maze_names, load_maze


@pytest.mark.parametrize("name", bundled_maze_names())
def test_check_env_passes(name: str) -> None:
    env = gym.make("mazelab/Grid-v0", maze=name)
    check_env(env.unwrapped, skip_render_check=False)


def test_make_by_path_equals_make_by_name() -> None:
    from mazelab.maze.io import resolve_maze_path

    by_path = gym.make("mazelab/Grid-v0", maze=str(resolve_maze_path("lab-6x6-6")))
    assert by_path.unwrapped.maze == load_maze("lab-6x6-6")  # type: ignore[attr-defined]


def test_shortest_path_reaches_the_goal_with_reward_100() -> None:
    maze = load_maze("dyna-18x12")
    env = GridEnv(maze)
    obs, _ = env.reset(seed=0)
    path = shortest_path(maze)
    total = 0.0
    for a, b in itertools.pairwise(path):
        obs, reward, terminated, truncated, info = env.step(Direction.between(a, b))
        total += float(reward)
        assert not info["bumped"]
    assert terminated
    assert not truncated
    assert total == GOAL_REWARD
    assert maze.cell(int(obs)) in maze.goal_cells


def test_bump_stays_in_place_and_costs_the_penalty() -> None:
    env = GridEnv("lab-6x6-6", bump_penalty=100.0)
    obs, info = env.reset()
    assert info["blocked"] == (False, False, True, True)
    assert list(info["action_mask"]) == [1, 1, 0, 0]
    obs2, reward, *_rest, info2 = env.step(Direction.W)
    assert obs2 == obs
    assert info2["bumped"]
    assert reward == -100.0
    assert info2["next_states"][Direction.N] == int(obs) - 6


def test_step_cap_truncates() -> None:
    env = GridEnv("lab-15x15", max_steps=3)
    env.reset()
    results = [env.step(Direction.W) for _ in range(3)]
    assert [r[3] for r in results] == [False, False, True]


def test_transition_table_matches_step() -> None:
    env = GridEnv("lab-6x6-12")
    maze = env.maze
    for s in range(maze.n_cells):
        cell = maze.cell(s)
        if not maze.is_free(cell) or cell in maze.goal_cells:
            continue
        for a in range(4):
            env.reset()
            env._cell = cell
            obs, reward, terminated, _, _ = env.step(a)
            ((prob, s2, r2, t2),) = env.P[s][a]
            assert (prob, s2, r2, t2) == (1.0, int(obs), float(reward), terminated)


def test_two_seeded_rollouts_are_identical() -> None:
    def rollout(seed: int) -> list[tuple[int, float, bool]]:
        env = gym.make("mazelab/Grid-v0", maze="lab-15x15", max_steps=300)
        rng = np.random.default_rng(seed)
        env.reset(seed=seed)
        out = []
        for _ in range(300):
            obs, reward, terminated, truncated, _ = env.step(int(rng.integers(4)))
            out.append((int(obs), float(reward), terminated))
            if terminated or truncated:
                break
        return out

    assert rollout(3) == rollout(3)
    assert rollout(3) != rollout(4)


def test_renders_ansi_and_rgb() -> None:
    text = GridEnv("lab-6x6-6", render_mode="ansi")
    text.reset()
    frame = text.render()
    assert isinstance(frame, str)
    assert frame.splitlines()[5][0] == "A"
    image_env = GridEnv("lab-6x6-6", render_mode="rgb_array")
    image_env.reset()
    image = image_env.render()
    assert isinstance(image, np.ndarray)
    assert image.shape == (96, 96, 3)
    assert image.dtype == np.uint8
