"""The paper's §4.1 experiment on the grid: learners × seeds, common random numbers."""

from __future__ import annotations

import functools
import logging
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from learners.registry import learner_names
from learners.schedule import EpsilonSchedule
from mazelab.errors import ConfigError
from mazelab.maze.graph import shortest_path_length
from mazelab.maze.io import load_maze
from mazelab.maze.model import Maze
from mazelab.seeding import check_seed, make_rng
from mazelab.simulation.exploration_floor import exploration_floor
from mazelab.simulation.factory import build_learner, build_schedule
from mazelab.simulation.fast_grid import FastGrid
from mazelab.simulation.presets import PAPER_RESULTS, get_preset, paper_comparable
from mazelab.simulation.training import greedy_path_length, run_trials
from mazelab.simulation.warm_start import save_learner
from mazelab.stats import mean_ci95, percentile_of

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class SimulationConfig:
    """Which maze, learners, seeds and parameters a simulation runs."""

    maze: str = "dyna-18x12"
    learners: tuple[str, ...] = tuple(learner_names())
    seeds: int = 30
    trials: int = 1000
    preset: str = "paper"
    overrides: Mapping[str, Any] = field(default_factory=dict)
    first_seed: int = 0
    save_learners: str | None = None  # a folder: each learner's state, a warm-start source

    def __post_init__(self) -> None:
        known = learner_names()
        for name in self.learners:
            if name not in known:
                raise ConfigError("learners", f"unknown learner {name!r}", allowed=", ".join(known))
        if self.seeds < 1:
            raise ConfigError("seeds", f"{self.seeds}", allowed="a positive integer")
        if self.trials < 1:
            raise ConfigError("trials", f"{self.trials}", allowed="a positive integer")
        check_seed("first_seed", self.first_seed)
        get_preset(self.preset)

    def learner_params(self, learner: str) -> dict[str, Any]:
        """The parameters `learner` runs with (preset, then overrides)."""
        overrides = {k: v for k, v in self.overrides.items() if not k.startswith("epsilon_")}
        return get_preset(self.preset).params_for(learner, overrides)

    def schedule(self, learner: str) -> EpsilonSchedule:
        """A fresh ε schedule for `learner` (preset, per-learner, then epsilon_* overrides)."""
        return build_schedule(get_preset(self.preset).epsilon_for(learner, self.overrides))


@dataclass
class RunResult:
    """One learner on one seed."""

    learner: str
    seed: int
    total_steps: int
    final_path: int | None
    bumps: int
    gave_up: int
    seconds: float
    steps_per_trial: list[int]


@functools.lru_cache(maxsize=8)
def _world(maze_name: str) -> FastGrid:
    return FastGrid(load_maze(maze_name))


def run_one(config: SimulationConfig, learner: str, seed: int) -> RunResult:
    """Train one learner for `config.trials` trials with the random streams of `seed`."""
    world = _world(config.maze)
    agent = build_learner(
        learner, world.n_states, world.n_actions, make_rng(seed, "learner"),
        config.learner_params(learner),
    )  # fmt: skip
    schedule = config.schedule(learner)
    stats = run_trials(agent, world, schedule, config.trials)
    if config.save_learners is not None:
        target = Path(config.save_learners) / f"{learner}-seed{seed}.json"
        save_learner(target, learner, world.maze, agent, schedule)
    return RunResult(
        learner=learner,
        seed=seed,
        total_steps=stats.total_steps,
        final_path=greedy_path_length(agent, world),
        bumps=stats.bumps,
        gave_up=stats.gave_up,
        seconds=stats.seconds,
        steps_per_trial=stats.steps_per_trial,
    )


def check_simulation(config: SimulationConfig) -> None:
    """A ConfigError, in one line, if a learner's parameters or ε schedule or the maze is
    bad: what a simulation would stop on, found before anything runs or is written."""
    for name in config.learners:
        build_learner(name, 4, 4, make_rng(0, "check"), config.learner_params(name))
        config.schedule(name)
    load_maze(config.maze)


def run_simulation(
    config: SimulationConfig,
    jobs: int = 1,
    on_result: Callable[[RunResult], None] | None = None,
) -> list[RunResult]:
    """Every learner × seed, in a process pool of `jobs` workers (1: in this process)."""
    check_simulation(config)  # fail fast on bad parameters, before any worker starts
    tasks = [
        (name, seed)
        for seed in range(config.first_seed, config.first_seed + config.seeds)
        for name in config.learners
    ]
    results: list[RunResult] = []
    if jobs <= 1:
        for name, seed in tasks:
            results.append(run_one(config, name, seed))
            if on_result is not None:
                on_result(results[-1])
    else:
        with ProcessPoolExecutor(max_workers=jobs) as pool:
            futures = [pool.submit(run_one, config, name, seed) for name, seed in tasks]
            for future in as_completed(futures):
                results.append(future.result())
                if on_result is not None:
                    on_result(results[-1])
    order = {name: i for i, name in enumerate(config.learners)}
    results.sort(key=lambda r: (order[r.learner], r.seed))
    return results


def summarize(config: SimulationConfig, results: Sequence[RunResult]) -> dict[str, Any]:
    """Per-learner means with 95% CIs, path optimality, steps above the exploration floor."""
    maze: Maze = load_maze(config.maze)
    shortest = shortest_path_length(maze)
    floors = {
        name: exploration_floor(maze, config.schedule(name).values_for(config.trials))
        for name in config.learners
    }
    summary: dict[str, Any] = {
        "maze": config.maze,
        "shortest_path": shortest,
        "seeds": config.seeds,
        "trials": config.trials,
        "preset": config.preset,
        "overrides": dict(config.overrides),
        "exploration_floor_paper_schedule_steps": exploration_floor(
            maze, EpsilonSchedule().values_for(config.trials)
        ),
        "learners": {},
    }
    for name in config.learners:
        runs = [r for r in results if r.learner == name]
        totals = [r.total_steps for r in runs]
        mean, ci = mean_ci95(totals)
        paths = [r.final_path if r.final_path is not None else np.inf for r in runs]
        entry: dict[str, Any] = {
            "params": config.learner_params(name),
            "total_steps_mean": mean,
            "total_steps_ci95": ci,
            "total_steps_min": min(totals),
            "total_steps_max": max(totals),
            "final_path_median": _finite_or_none(float(np.median(paths))),
            "final_path_min": _finite_or_none(float(np.min(paths))),
            "final_path_max": _finite_or_none(float(np.max(paths))),
            "optimal_path_fraction": sum(1 for p in paths if p == shortest) / len(runs),
            "looping_path_fraction": sum(1 for p in paths if np.isinf(p)) / len(runs),
            "epsilon": asdict(config.schedule(name)),
            "exploration_floor_steps": floors[name],
            "steps_above_floor_mean": mean - floors[name],
            "seconds_per_run_mean": float(np.mean([r.seconds for r in runs])),
            "bumps_mean": float(np.mean([r.bumps for r in runs])),
        }
        paper = PAPER_RESULTS.get(name) if paper_comparable(maze.name, config.trials) else None
        if paper is not None:
            entry["paper"] = {
                **paper,
                "total_steps_percentile": percentile_of(paper["total_steps"], totals),
                "final_path_percentile": percentile_of(paper["final_path"], paths),
            }
        summary["learners"][name] = entry
    summary["learner_params"] = {n: config.learner_params(n) for n in config.learners}
    return summary


def _finite_or_none(value: float) -> float | None:
    return None if not np.isfinite(value) else value
