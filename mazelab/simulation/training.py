"""Training loops: a learner, a world, the ε schedule, a number of successful trials."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

from learners.base import Learner
from learners.schedule import EpsilonSchedule

DEFAULT_STEP_LIMIT = 20_000_000


class World(Protocol):
    """A tabular world the training loop can drive (FastGrid, or a gym env adapter)."""

    def reset(self) -> tuple[int, dict[str, Any]]:
        """Start an attempt: (state, info)."""

    def step(self, state: int, action: int) -> tuple[int, float, bool, dict[str, Any]]:
        """One move: (next state, reward, terminated, info); info may say `truncated`."""

    def succeeded(self, reward: float, terminated: bool) -> bool:
        """Whether a termination counts as a found path."""


@dataclass
class TrialStats:
    """What a training run measured."""

    steps_per_trial: list[int] = field(default_factory=list)
    total_steps: int = 0
    bumps: int = 0
    gave_up: int = 0
    seconds: float = 0.0


class StepLimitExceeded(RuntimeError):
    """A run took more steps than its limit without finishing its trials."""


def run_trials(
    learner: Learner,
    world: World,
    schedule: EpsilonSchedule,
    trials: int,
    *,
    step_limit: int = DEFAULT_STEP_LIMIT,
    on_trial: Callable[[int, int], None] | None = None,
) -> TrialStats:
    """Run until `trials` attempts have reached the goal; ε drops after each success.

    An attempt the learner gives up (dead end, step cap) sends the agent back to the start;
    its steps count toward the trial in progress. `on_trial(index, steps)` is called after
    each successful trial.
    """
    stats = TrialStats()
    started = time.perf_counter()
    act, update, step, gives_up = learner.act, learner.update, world.step, learner.gives_up
    epsilon = schedule.value
    trial_steps = total_steps = bumps = 0
    state, info = world.reset()
    learner.begin_trial(state, info)
    while len(stats.steps_per_trial) < trials:
        action = act(state, epsilon, None, info)
        nxt, reward, terminated, info = step(state, action)
        update(state, action, reward, nxt, terminated, info)
        trial_steps += 1
        total_steps += 1
        if info["bumped"]:
            bumps += 1
        state = nxt
        if terminated or gives_up() or info.get("truncated", False):
            learner.end_trial()
            if terminated and world.succeeded(reward, terminated):
                stats.steps_per_trial.append(trial_steps)
                schedule.on_trial_end(success=True)
                epsilon = schedule.value
                if on_trial is not None:
                    on_trial(len(stats.steps_per_trial), trial_steps)
                trial_steps = 0
            else:
                stats.gave_up += 1
            state, info = world.reset()
            learner.begin_trial(state, info)
        if total_steps >= step_limit:
            raise StepLimitExceeded(
                f"{total_steps} steps without finishing {trials} trials "
                f"({len(stats.steps_per_trial)} done)"
            )
    stats.total_steps, stats.bumps = total_steps, bumps
    stats.seconds = time.perf_counter() - started
    return stats


@dataclass(frozen=True)
class Rollout:
    """A greedy rollout: moves taken, undiscounted return, whether a goal was reached."""

    steps: int
    total_reward: float
    reached: bool
    looped: bool


def greedy_rollout(learner: Learner, world: World, max_steps: int | None = None) -> Rollout:
    """Follow the greedy policy from the start until a goal, a loop or `max_steps`.

    Ties go to the lowest action index, so the answer does not depend on the random stream.
    A learner that uses environmental information follows its own mask (no blocked action,
    no revisit), as the robot would; others may bump, and a bump or a revisit is a loop.
    """
    state, info = world.reset()
    seen = {state}
    limit = max_steps if max_steps is not None else 10 * _n_states(learner)
    masked = learner.uses_environment_info
    total = 0.0
    for steps in range(1, limit + 1):
        row = learner.row(state)
        actions = list(range(len(row)))
        if masked:
            blocked = info.get("blocked")
            actions = [
                a
                for a in actions
                if not (blocked is not None and blocked[a])
                and int(info["next_states"][a]) not in seen
            ] or actions
        best = max(row[a] for a in actions)
        action = next(a for a in actions if row[a] == best)
        nxt, reward, terminated, info = world.step(state, action)
        total += reward
        if terminated:
            return Rollout(steps, total, world.succeeded(reward, terminated), looped=False)
        if nxt in seen or info.get("truncated", False):
            return Rollout(steps, total, reached=False, looped=True)
        seen.add(nxt)
        state = nxt
    return Rollout(limit, total, reached=False, looped=True)


def greedy_path_length(learner: Learner, world: World, max_steps: int | None = None) -> int | None:
    """Moves of the greedy path from the start to a goal; None if it loops (see greedy_rollout)."""
    rollout = greedy_rollout(learner, world, max_steps)
    return rollout.steps if rollout.reached else None


def _n_states(learner: Learner) -> int:
    return int(learner.n_states)
