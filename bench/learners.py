"""Learner speed: steps per second against an inline Q-learning loop, the Q(λ) complexity
claim, and the whole simulation table. Run: python -m bench.learners [--quick]"""

from __future__ import annotations

import argparse
import time

import numpy as np

from bench.common import best_of, machine
from learners import EpsilonSchedule, FastQLambda, PengQLambda, learner_names, make_learner
from mazelab.maze.io import load_maze
from mazelab.seeding import make_rng
from mazelab.simulation.fast_grid import FastGrid
from mazelab.simulation.simulate import SimulationConfig, run_simulation
from mazelab.simulation.training import run_trials

MAZE = "dyna-18x12"
Transition = tuple[int, int, float, int, bool]


def inline_q_loop(world: FastGrid, trials: int, draws: list[float]) -> int:
    """The baseline: Q-learning written inline on the same tables; returns steps taken.

    `draws` are uniform numbers drawn beforehand (two per step), so their cost is not timed.
    """
    q = [[0.0] * 4 for _ in range(world.n_states)]
    nxt, rew, term = world.next_state, world.reward, world.terminal
    alpha, gamma, start = 0.5, 0.95, world.start
    successes, steps, state, pos, eps = 0, 0, start, 0, 0.9
    while successes < trials:
        row = q[state]
        if draws[pos] < eps:
            a = int(draws[pos + 1] * 4)
        else:
            best = max(row)
            ties = [b for b in range(4) if row[b] == best]
            a = ties[0] if len(ties) == 1 else ties[int(draws[pos + 1] * len(ties))]
        pos += 2
        s2, r, t = nxt[state][a], rew[state][a], term[state][a]
        row[a] += alpha * ((r if t else r + gamma * max(q[s2])) - row[a])
        steps += 1
        if t:
            successes += 1
            eps = max(0.1, 0.9 - 0.05 * successes)
            state = start
        else:
            state = s2
    return steps


def per_step_us(world: FastGrid, name: str, trials: int, seeds: int, repeats: int = 3) -> float:
    """Microseconds per step over `seeds` training runs; each run timed best of `repeats`."""
    total_s, total_steps = 0.0, 0
    for seed in range(seeds):

        def run(seed: int = seed) -> int:
            learner = make_learner(name, world.n_states, 4, make_rng(seed, "learner"))
            return run_trials(learner, world, EpsilonSchedule(), trials).total_steps

        seconds, steps = best_of(repeats, run)
        total_s += seconds
        total_steps += steps
    return 1e6 * total_s / total_steps


def trace_stream(world: FastGrid, steps: int) -> list[Transition]:
    """A fixed ε-greedy-free transition stream (uniform random walk, restarts at the goal)."""
    rng = np.random.default_rng(3)
    stream, state = [], world.start
    for _ in range(steps):
        a = int(rng.integers(4))
        s2, r, t, _ = world.step(state, a)
        stream.append((state, a, r, s2, t))
        state = world.start if t else s2
    return stream


def stream_cost(
    learner: PengQLambda | FastQLambda, stream: list[Transition]
) -> tuple[float, float]:
    """Microseconds per step (read the row as `act` would, then update) and mean live traces."""
    live = 0
    started = time.perf_counter()
    for s, a, r, s2, t in stream:
        learner.row(s)
        learner.update(s, a, r, s2, t)
        if t:
            learner.end_trial()
        live += len(learner.history)
    return 1e6 * (time.perf_counter() - started) / len(stream), live / len(stream)


def _learner(kind: str, world: FastGrid, threshold: float) -> PengQLambda | FastQLambda:
    if kind == "q-lambda":
        return PengQLambda(world.n_states, 4, np.random.default_rng(0), trace_threshold=threshold)
    return FastQLambda(world.n_states, 4, np.random.default_rng(0), drop_threshold=threshold)


def complexity(
    world: FastGrid, steps: int, thresholds: tuple[float, float] = (1e-4, 1e-24)
) -> None:
    """The paper's claim: fast Q(λ)'s cost stays flat as traces grow; Peng's grows with them."""
    stream = trace_stream(world, steps)
    print(f"\nQ(λ) complexity on one {steps}-step random-walk stream (λ 0.9, γ 0.95):")
    print(f"{'learner':16s} {'threshold':>10s} {'live traces':>12s} {'µs/step':>9s}")
    rows = {}
    for kind in ("q-lambda", "fast-q-lambda"):
        for threshold in thresholds:
            runs = [stream_cost(_learner(kind, world, threshold), stream) for _ in range(3)]
            rows[(kind, threshold)] = min(runs)
            cost, live = rows[(kind, threshold)]
            print(f"{kind:16s} {threshold:>10.0e} {live:>12.1f} {cost:>9.2f}")
    for kind in ("q-lambda", "fast-q-lambda"):
        (c0, l0), (c1, l1) = rows[(kind, thresholds[0])], rows[(kind, thresholds[1])]
        print(f"{kind:16s} live traces x{l1 / l0:.2f} -> cost per step x{c1 / c0:.2f}")
    print("target: with traces x4, fast-q-lambda cost x <= 1.5 and q-lambda cost x >= 3")


def main() -> None:
    """Print every figure with the baseline measured in this process."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer trials and seeds")
    args = parser.parse_args()
    trials, seeds, table_seeds = (200, 2, 4) if args.quick else (1000, 3, 30)
    world = FastGrid(load_maze(MAZE))
    print(f"machine: {machine()}")
    print(f"maze {MAZE}, paper parameters, {trials} trials x {seeds} seeds per learner\n")
    draws = np.random.default_rng(0).random(4_000_000).tolist()
    base_s, base_steps = best_of(5, lambda: inline_q_loop(world, trials, draws))
    base_us = 1e6 * base_s / base_steps
    label = "baseline inline Q loop"
    print(f"{label:24s} {base_us:7.2f} µs/step {1e6 / base_us:>10,.0f} steps/s   x1.00")
    for name in learner_names():
        us = per_step_us(world, name, trials, seeds)
        print(f"{name:24s} {us:7.2f} µs/step {1e6 / us:>10,.0f} steps/s   x{us / base_us:.2f}")
    print(
        "target: every learner within x3 of the baseline, except q-lambda (cost grows with traces)"
    )
    complexity(world, 20_000 if args.quick else 60_000)
    config = SimulationConfig(maze=MAZE, seeds=table_seeds, trials=1000)
    started = time.perf_counter()
    run_simulation(config, jobs=2)
    wall = time.perf_counter() - started
    print(
        f"\nwhole table: {len(config.learners)} learners x {table_seeds} seeds x 1000 trials, "
        f"--jobs 2: {wall:.1f} s (target < 60 s for 30 seeds)"
    )


if __name__ == "__main__":
    main()
