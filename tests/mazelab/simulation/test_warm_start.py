"""Warm starts: what a source carries, what is refused, and that it pays on the grid."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from learners.schedule import EpsilonSchedule
from mazelab.errors import ConfigError
from mazelab.maze.generate import move_obstacles
from mazelab.maze.graph import shortest_path_length
from mazelab.maze.io import load_maze
from mazelab.maze.model import Maze
from mazelab.seeding import make_rng
from mazelab.simulation.factory import build_learner
from mazelab.simulation.fast_grid import FastGrid
from mazelab.simulation.simulate import SimulationConfig, run_one
from mazelab.simulation.training import run_trials
from mazelab.simulation.warm_start import (
    LearnerSource,
    init_learner,
    maze_record,
    read_source,
    save_learner,
    warm_start,
)

LAB = load_maze("lab-15x15")


def _trained(learner: str, maze: Maze, trials: int, seed: int = 0):  # type: ignore[no-untyped-def]
    config = SimulationConfig(maze="lab-15x15", learners=(learner,), trials=trials, preset="lab")
    world = FastGrid(maze)
    agent = build_learner(
        learner, world.n_states, 4, make_rng(seed, "learner"), config.learner_params(learner)
    )
    schedule = config.schedule(learner)
    run_trials(agent, world, schedule, trials)
    return agent, schedule, config


def _fresh(learner: str, config: SimulationConfig, seed: int):  # type: ignore[no-untyped-def]
    agent = build_learner(
        learner, LAB.n_cells, 4, make_rng(seed + 1000, "learner"), config.learner_params(learner)
    )
    return agent, config.schedule(learner)


def test_a_saved_learner_comes_back_with_its_q_table_model_and_epsilon(tmp_path: Path) -> None:
    agent, schedule, config = _trained("env-dyna", LAB, 10)
    save_learner(tmp_path / "a.json", "env-dyna", LAB, agent, schedule)
    fresh, fresh_schedule = _fresh("env-dyna", config, 0)
    report = warm_start(read_source(tmp_path / "a.json"), "env-dyna", fresh, fresh_schedule, LAB)
    assert np.array_equal(fresh.q_table(), agent.q_table())
    assert fresh.inner.model == agent.inner.model
    assert fresh.known_blocked == agent.known_blocked
    assert fresh_schedule.value == schedule.value == pytest.approx(0.4)
    assert report["same_layout"] is True
    assert report["carried"][:3] == ["Q table", "model", "bump memory"]


def test_another_layout_drops_the_bump_memory_and_says_so(tmp_path: Path) -> None:
    agent, schedule, config = _trained("env-q", LAB, 5)
    agent.known_blocked = {5: {1}}  # a bump the robot's IR missed, remembered
    save_learner(tmp_path / "a.json", "env-q", LAB, agent, schedule)
    moved = move_obstacles(LAB, 3, np.random.default_rng(1))
    fresh, fresh_schedule = _fresh("env-q", config, 0)
    report = warm_start(read_source(tmp_path / "a.json"), "env-q", fresh, fresh_schedule, moved)
    assert report["same_layout"] is False
    assert fresh.known_blocked == {}
    assert "bump memory (another layout)" in report["dropped"]


def test_an_epsilon_override_restarts_the_schedule(tmp_path: Path) -> None:
    agent, schedule, config = _trained("env-q", LAB, 5)
    save_learner(tmp_path / "a.json", "env-q", LAB, agent, schedule)
    fresh, fresh_schedule = _fresh("env-q", config, 0)
    report = init_learner(str(tmp_path / "a.json"), "env-q", fresh, fresh_schedule, LAB,
                          {"epsilon_start": 0.5})  # fmt: skip
    assert report is not None
    assert fresh_schedule.successes == 0
    assert "epsilon position (restarted)" in report["dropped"]


def test_another_learner_or_size_is_refused_in_one_line_naming_both(tmp_path: Path) -> None:
    agent, schedule, config = _trained("q", LAB, 2)
    save_learner(tmp_path / "q.json", "q", LAB, agent, schedule)
    source = read_source(tmp_path / "q.json")
    fresh, fresh_schedule = _fresh("dyna", config, 0)
    with pytest.raises(ConfigError, match=r"holds a 'q' learner, this run's is 'dyna'") as info:
        warm_start(source, "dyna", fresh, fresh_schedule, LAB)
    assert "\n" not in str(info.value)
    small = load_maze("lab-6x6-6")
    q_small = build_learner("q", small.n_cells, 4, make_rng(0, "l"), {})
    with pytest.raises(ConfigError, match=r"15x15 maze \(lab-15x15\), this run's is 6x6"):
        warm_start(source, "q", q_small, fresh_schedule, small)
    with pytest.raises(ConfigError, match="does not exist"):
        read_source(tmp_path / "nothing.json")
    (tmp_path / "other.json").write_text(json.dumps({"x": 1}), encoding="utf-8")
    with pytest.raises(ConfigError, match="neither a checkpoint nor a saved learner"):
        read_source(tmp_path / "other.json")


def test_moved_obstacles_keep_the_count_and_the_goal_reachable() -> None:
    for k in (0, 2, 5, 10):
        moved = move_obstacles(LAB, k, np.random.default_rng(k))
        assert len(moved.obstacles) == len(LAB.obstacles)
        before = {o.cell for o in LAB.obstacles}
        after = {o.cell for o in moved.obstacles}
        assert len(after - before) == k, f"k={k}: {len(after - before)} cells changed"
        assert shortest_path_length(moved) > 0
    again = move_obstacles(LAB, 5, np.random.default_rng(5))
    assert again == move_obstacles(LAB, 5, np.random.default_rng(5)), "seeded"


@pytest.mark.parametrize(("learner", "k", "at_least"), [("q", 0, 0.5), ("q", 5, 0.5),
                         ("dyna", 5, 0.4), ("env-dyna", 0, 0.25), ("env-q", 0, 0.25)])  # fmt: skip
def test_a_warm_start_saves_actions_on_the_grid(learner: str, k: int, at_least: float) -> None:
    saved = []
    for seed in range(4):
        agent, schedule, config = _trained(learner, LAB, 25, seed)
        maze = move_obstacles(LAB, k, np.random.default_rng(100 + seed))
        world = FastGrid(maze)
        scratch, scratch_schedule = _fresh(learner, config, seed)
        cold = run_trials(scratch, world, scratch_schedule, 25).total_steps
        warm_agent, warm_schedule = _fresh(learner, config, seed)
        warm_start_report = warm_start(
            read_source_from(agent, schedule, maze, learner), learner, warm_agent,
            warm_schedule, maze,
        )  # fmt: skip
        assert warm_start_report["same_layout"] is (k == 0)
        warm = run_trials(warm_agent, world, warm_schedule, 25).total_steps
        saved.append(1 - warm / cold)
    assert float(np.mean(saved)) >= at_least, f"{learner}, k={k}: saved {np.round(saved, 2)}"


def read_source_from(
    agent: Any, schedule: EpsilonSchedule, maze: Maze, learner: str
) -> LearnerSource:
    """The source a saved learner file gives, without the file (pretrained on LAB)."""
    del maze
    return LearnerSource("memory", learner, maze_record(LAB), agent.state_dict(),
                         schedule.state_dict())  # fmt: skip


def test_simulate_saves_a_learner_per_seed(tmp_path: Path) -> None:
    config = SimulationConfig(maze="lab-6x6-6", learners=("dyna",), seeds=1, trials=3,
                              preset="lab", save_learners=str(tmp_path))  # fmt: skip
    run_one(config, "dyna", 0)
    source = read_source(tmp_path / "dyna-seed0.json")
    assert source.learner == "dyna"
    assert source.maze["rows"] == 6


def test_a_simulation_folder_given_whole_points_at_its_learners(tmp_path: Path) -> None:
    saved = tmp_path / "sim" / "learners"
    saved.mkdir(parents=True)  # as `simulate --save-learners` makes it
    config = SimulationConfig(maze="lab-6x6-6", learners=("q",), seeds=1, trials=2,
                              preset="lab", save_learners=str(saved))  # fmt: skip
    run_one(config, "q", 0)
    with pytest.raises(ConfigError) as raised:
        read_source(tmp_path / "sim")
    assert f"give one of its learners, such as {saved / 'q-seed0.json'}" in str(raised.value)
    with pytest.raises(ConfigError) as raised:
        read_source(tmp_path)  # a plain folder: no hint
    assert "such as" not in str(raised.value)
