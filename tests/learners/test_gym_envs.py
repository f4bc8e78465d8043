"""The learners on Gymnasium's own toy-text envs: the greedy policy reaches the optimal return."""

from __future__ import annotations

import gymnasium as gym
import pytest

from learners import EpsilonSchedule, learner_names, make_learner
from mazelab.seeding import make_rng
from mazelab.simulation.gym_world import GymWorld
from mazelab.simulation.training import greedy_rollout, run_trials

PENG_FAMILY = ("q-lambda", "fast-q-lambda")
CLIFF_OPTIMAL = -13.0


@pytest.mark.parametrize("name", learner_names())
def test_frozen_lake_non_slippery(name: str) -> None:
    env = gym.make("FrozenLake-v1", is_slippery=False)
    world = GymWorld(env, success=lambda r, t: t and r > 0, transition_info=True)
    learner = make_learner(name, world.n_states, world.n_actions, make_rng(1, "learner"))
    run_trials(learner, world, EpsilonSchedule(), 200)
    rollout = greedy_rollout(learner, world)
    assert rollout.reached, f"{name}: greedy policy misses the goal"
    assert rollout.total_reward == 1.0


def _train_cliff(name: str, seed: int, params: dict[str, float]) -> float:
    world = GymWorld(gym.make("CliffWalking-v1"), seed=seed, transition_info=True)
    learner = make_learner(name, world.n_states, world.n_actions, make_rng(seed, "learner"), params)
    run_trials(learner, world, EpsilonSchedule(0.9, 0.01, 0.01), 1000)
    rollout = greedy_rollout(learner, world)
    assert rollout.reached, f"{name}: greedy policy on CliffWalking loops"
    return rollout.total_reward


@pytest.mark.slow
@pytest.mark.parametrize("name", [n for n in learner_names() if n not in PENG_FAMILY])
def test_cliff_walking_reaches_the_optimal_return(name: str) -> None:
    # Rewards are negative here, so Q0 = 0 is optimistic; the environmental-information mask
    # never lets some actions be tried, and their optimistic zeros would poison V. A
    # pessimistic start keeps untried actions out of the max.
    params = {"q0": -50.0} if name.startswith("env-") else {}
    assert _train_cliff(name, 0, params) == CLIFF_OPTIMAL, f"{name}: not the cliff-edge path"


@pytest.mark.slow
@pytest.mark.parametrize("name", PENG_FAMILY)
def test_peng_q_lambda_learns_the_safer_cliff_path(name: str) -> None:
    """Peng & Williams Q(λ) is not Q-learning: while ε > 0 its traces carry the exploratory
    falls back to the cliff edge, so it settles on a path away from the cliff (like SARSA)."""
    total = _train_cliff(name, 0, {})
    assert -100.0 < total < CLIFF_OPTIMAL, f"{name}: return {total}"
