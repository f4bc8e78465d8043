"""The README's first command learns: its setting ends on a shortest path, not only on the
lab maze it names but on generated mazes of the same size (on the grid, and one on the twin)."""

from __future__ import annotations

import shlex
from pathlib import Path

import numpy as np
import pytest

from mazelab.maze.generate import random_maze
from mazelab.maze.graph import shortest_path_length
from mazelab.maze.io import load_maze, save_maze
from mazelab.maze.model import Maze
from mazelab.runs.config import RunConfig
from mazelab.runs.launch import start_run
from mazelab.simulation.simulate import SimulationConfig, run_one
from tests.test_readme import readme_commands


def first_command_options() -> dict[str, str]:
    """--maze, --learner, --trials (and any other option) of the README's first command."""
    words = shlex.split(readme_commands()[0].split("&&")[-1])
    assert words[0].endswith("mazelab"), words
    assert words[1] == "run", words
    options = dict(zip(words[2::2], words[3::2], strict=True))
    assert {"--maze", "--learner", "--trials"} <= set(options), options
    return options


def generated_like(maze: Maze, k: int) -> Maze:
    """A solvable maze of the same size and obstacle count, start and goal where the lab's are."""
    return random_maze(
        maze.rows, maze.cols, len(maze.obstacles), np.random.default_rng(100 + k),
        start=maze.start, goal=maze.goals[0], name=f"generated-{k}",
    )  # fmt: skip


def test_the_first_command_settles_on_the_lab_maze_on_the_grid() -> None:
    options = first_command_options()
    learner, trials = options["--learner"], int(options["--trials"])
    config = SimulationConfig(maze=options["--maze"], learners=(learner,), trials=trials,
                              seeds=1, preset="lab")  # fmt: skip
    result = run_one(config, learner, 0)
    assert result.final_path == shortest_path_length(load_maze(options["--maze"]))


@pytest.mark.parametrize("k", range(4))
def test_the_first_command_settles_on_generated_mazes_on_the_grid(k: int, tmp_path: Path) -> None:
    options = first_command_options()
    learner, trials = options["--learner"], int(options["--trials"])
    maze = generated_like(load_maze(options["--maze"]), k)
    path = tmp_path / f"{maze.name}.yaml"
    save_maze(maze, path)
    config = SimulationConfig(maze=str(path), learners=(learner,), trials=trials, seeds=1,
                              preset="lab")  # fmt: skip
    for seed in (0, 1):
        result = run_one(config, learner, seed)
        assert result.final_path == shortest_path_length(maze), (
            f"{maze.name}, seed {seed}: {learner} ends on {result.final_path}"
        )


@pytest.mark.slow
def test_the_first_command_settles_on_a_generated_maze_on_the_twin(tmp_path: Path) -> None:
    options = first_command_options()
    maze = generated_like(load_maze(options["--maze"]), 0)
    path = tmp_path / "generated.yaml"
    save_maze(maze, path)
    config = RunConfig(maze=str(path), learner=options["--learner"],
                       trials=int(options["--trials"]), seed=0)  # fmt: skip
    _, summary = start_run(config, tmp_path / "run")
    assert summary["final_path_length"] == shortest_path_length(maze), summary["final_path"]
