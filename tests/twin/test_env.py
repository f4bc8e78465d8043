"""`mazelab/Twin-v0` through Gymnasium."""

from __future__ import annotations

import itertools

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import mazelab  # noqa: F401  (registers the envs)


@pytest.mark.slow
def test_check_env_passes() -> None:
    env = gym.make("mazelab/Twin-v0", maze="lab-6x6-6", render_mode="rgb_array")
    try:
        check_env(env.unwrapped)
    finally:
        env.close()


def test_step_reports_outcome_readings_and_true_pose() -> None:
    env = gym.make("mazelab/Twin-v0", maze="lab-6x6-6", noise_scale=0.0)
    try:
        obs, info = env.reset(seed=0)
        assert info["blocked"] == (False, False, True, True), "start cell: S and W are walls"
        obs2, _reward, _terminated, _truncated, info = env.step(0)
        assert info["outcome"] == "MOVED"
        assert int(obs2) == int(obs) - 6
        assert set(info["readings"]) >= {"ir_counts", "line_counts", "touch", "heading"}
        assert len(info["true_pose"]) == 3
        _, _, _, _, info = env.step(3)
        assert info["outcome"] == "BLOCKED"
        assert info["bumped"]
    finally:
        env.close()


def test_reaching_the_goal_terminates_with_100() -> None:
    from mazelab.directions import Direction
    from mazelab.maze.graph import shortest_path

    env = gym.make("mazelab/Twin-v0", maze="lab-6x6-6", noise_scale=0.0, render_mode="rgb_array")
    try:
        env.reset(seed=0)
        maze = env.unwrapped.maze  # type: ignore[attr-defined]
        path = shortest_path(maze)
        total, terminated = 0.0, False
        for a, b in itertools.pairwise(path):
            _, reward, terminated, _, _ = env.step(int(Direction.between(a, b)))
            total += float(reward)
        assert terminated
        assert total == 100.0
        frame = np.asarray(env.render())
        assert frame.shape == (480, 512, 3), "rgb_array renders the overhead camera's frame"
        assert frame.dtype == np.uint8
        assert frame.max() >= 200, "the white disc and the tape are in the frame"
    finally:
        env.close()


@pytest.mark.slow
def test_check_env_passes_through_a_lab_cameras_profile() -> None:
    # `poor` is 320 x 240: render() gives its frames; a size given overrides the profile's
    env = gym.make("mazelab/Twin-v0", maze="lab-6x6-6", camera_profile="poor",
                   render_mode="rgb_array")  # fmt: skip
    try:
        check_env(env.unwrapped)
        env.reset(seed=0)
        assert np.asarray(env.render()).shape == (240, 320, 3)
    finally:
        env.close()
    env = gym.make("mazelab/Twin-v0", maze="lab-6x6-6", camera_profile="webcam",
                   camera_width=256, camera_height=240, render_mode="rgb_array")  # fmt: skip
    try:
        env.reset(seed=0)
        assert np.asarray(env.render()).shape == (240, 256, 3)
    finally:
        env.close()


def test_an_unknown_camera_profile_is_refused_in_one_line() -> None:
    from mazelab.errors import ConfigError

    with pytest.raises(ConfigError, match="no profile 'fisheye'") as raised:
        gym.make("mazelab/Twin-v0", maze="lab-6x6-6", camera_profile="fisheye")
    assert "\n" not in str(raised.value)
