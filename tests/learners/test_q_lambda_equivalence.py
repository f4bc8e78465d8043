"""Fast online Q(λ) and the history-list Peng & Williams Q(λ) against a full-table oracle."""

from __future__ import annotations

import numpy as np
import pytest

from learners import FastQLambda, PengQLambda, TabularLearner, WatkinsQLambda
from mazelab.envs.grid import GridEnv
from tests.learners.oracles import full_table_peng, full_table_watkins, random_walk_stream

ALPHA, GAMMA, LAM = 0.5, 0.95, 0.9


def feed(learner: TabularLearner, stream: list[list[tuple[int, int, float, int, bool]]]) -> None:
    for trial in stream:
        for s, a, r, s2, terminated in trial:
            learner.update(s, a, r, s2, terminated)
        learner.end_trial()


@pytest.fixture(scope="module")
def stream() -> list[list[tuple[int, int, float, int, bool]]]:
    env = GridEnv("lab-6x6-6")
    data = random_walk_stream(env, np.random.default_rng(11), trials=60, max_steps=400)
    assert sum(len(t) for t in data) > 10_000, "the stream should be long enough to matter"
    return data


@pytest.mark.parametrize("traces", ["accumulating", "replacing"])
def test_fast_q_lambda_equals_full_table(
    stream: list[list[tuple[int, int, float, int, bool]]], traces: str
) -> None:
    oracle = full_table_peng(
        stream, 36, 4, alpha=ALPHA, gamma=GAMMA, lam=LAM, replacing=traces == "replacing"
    )
    fast = FastQLambda(
        36, 4, np.random.default_rng(0), lam=LAM, rescale_threshold=1e-6, drop_threshold=0.0,
        traces=traces,
    )  # fmt: skip
    feed(fast, stream)
    error = float(np.max(np.abs(fast.q_table() - oracle)))
    assert np.max(np.abs(oracle)) > 10, "the oracle should have learned something"
    assert error <= 1e-6, f"fast Q(λ) ({traces}) differs from the full table by {error:.3g}"


@pytest.mark.parametrize("traces", ["accumulating", "replacing"])
def test_history_list_peng_equals_full_table(
    stream: list[list[tuple[int, int, float, int, bool]]], traces: str
) -> None:
    oracle = full_table_peng(
        stream, 36, 4, alpha=ALPHA, gamma=GAMMA, lam=LAM, replacing=traces == "replacing"
    )
    peng = PengQLambda(36, 4, np.random.default_rng(0), lam=LAM, trace_threshold=0.0, traces=traces)
    feed(peng, stream)
    error = float(np.max(np.abs(peng.q_table() - oracle)))
    assert error <= 1e-9, f"history-list Q(λ) ({traces}) differs by {error:.3g}"


def test_fast_q_lambda_mid_trial_equals_full_table(
    stream: list[list[tuple[int, int, float, int, bool]]],
) -> None:
    """Mid-trial the lazy values, once settled, match too (no end-of-trial flush)."""
    trial = stream[0][:500]
    oracle = full_table_peng([trial], 36, 4, alpha=ALPHA, gamma=GAMMA, lam=LAM)
    fast = FastQLambda(36, 4, np.random.default_rng(0), lam=LAM, drop_threshold=0.0)
    for s, a, r, s2, terminated in trial:
        fast.update(s, a, r, s2, terminated)
    assert np.max(np.abs(fast.q_table() - oracle)) <= 1e-6


def long_rewarding_trial(steps: int) -> list[tuple[int, int, float, int, bool]]:
    """One trial with no end: bumps cost 100, the goal pays 100 and sends the walker home."""
    env = GridEnv("lab-6x6-6", bump_penalty=100.0)
    rng = np.random.default_rng(5)
    start = env.maze.state(env.maze.start)
    s, trial = start, []
    for _ in range(steps):
        a = int(rng.integers(4))
        ((_, s2, r, at_goal),) = env.P[s][a]
        trial.append((s, a, float(r), int(s2), False))
        s = start if at_goal else s2
    return trial


def test_rescaling_is_what_keeps_fast_q_lambda_exact() -> None:
    """Without rescaling φ^t underflows on a long trial and the result is unusable."""
    trial = [long_rewarding_trial(20_000)]
    oracle = full_table_peng(trial, 36, 4, alpha=ALPHA, gamma=GAMMA, lam=LAM)
    assert np.max(np.abs(oracle)) > 10
    rescaled = FastQLambda(36, 4, np.random.default_rng(0), lam=LAM, drop_threshold=0.0)
    feed(rescaled, trial)
    assert np.max(np.abs(rescaled.q_table() - oracle)) <= 1e-6
    never = FastQLambda(
        36, 4, np.random.default_rng(0), lam=LAM, rescale_threshold=1e-300, drop_threshold=0.0
    )
    with np.errstate(all="ignore"):
        feed(never, trial)
        table = never.q_table()
    error = np.abs(table - oracle)
    assert not np.all(error <= 1e-3), "without rescaling the error should show"


@pytest.mark.parametrize("traces", ["accumulating", "replacing"])
def test_watkins_equals_full_table(traces: str) -> None:
    """Watkins's Q(λ) through its own ε-greedy choices, replayed into a full-table oracle."""
    env = GridEnv("lab-6x6-12")
    learner = WatkinsQLambda(36, 4, np.random.default_rng(3), trace_threshold=0.0, traces=traces)
    start = env.maze.state(env.maze.start)
    episodes = []
    for _ in range(40):
        episode: list[tuple[int, int, float, int, bool, bool]] = []
        s = start
        a = learner.act(s, 0.3)
        for _ in range(500):
            ((_, s2, r, terminated),) = env.P[s][a]
            learner.update(s, a, float(r), int(s2), bool(terminated))
            if terminated:
                episode.append((s, a, float(r), int(s2), True, False))
                break
            row_before = learner.q_table()[s2]
            a2 = learner.act(int(s2), 0.3)
            episode.append(
                (s, a, float(r), int(s2), False, bool(row_before[a2] == row_before.max()))
            )
            s, a = int(s2), a2
        learner.end_trial()
        episodes.append(episode)
    oracle = full_table_watkins(
        episodes, 36, 4, alpha=ALPHA, gamma=GAMMA, lam=LAM, replacing=traces == "replacing"
    )
    assert np.max(np.abs(oracle)) > 10
    error = float(np.max(np.abs(learner.q_table() - oracle)))
    assert error <= 1e-9, f"Watkins's Q(λ) ({traces}) differs from the full table by {error:.3g}"
