"""`mazelab simulate`: the table, its files, common random numbers and bad input."""

from __future__ import annotations

import csv
import json
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from learners import Dyna, EpsilonSchedule, make_learner
from mazelab.cli.main import main
from mazelab.errors import ConfigError
from mazelab.maze.graph import shortest_path_length
from mazelab.maze.io import load_maze
from mazelab.seeding import make_rng
from mazelab.simulation.exploration_floor import expected_steps_to_goal
from mazelab.simulation.fast_grid import FastGrid
from mazelab.simulation.presets import get_preset
from mazelab.simulation.report import format_table
from mazelab.simulation.simulate import SimulationConfig, run_one, run_simulation, summarize
from mazelab.simulation.training import run_trials

REQUIRED = {
    "total_steps_mean",
    "total_steps_ci95",
    "final_path_median",
    "optimal_path_fraction",
    "steps_above_floor_mean",
    "seconds_per_run_mean",
}


def test_cli_writes_summary_runs_and_curves(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "sim"
    code = main(
        ["simulate", "--maze", "lab-6x6-6", "--learners", "q,dyna,env-q", "--seeds", "3",
         "--trials", "40", "--jobs", "2", "--out", str(out)]
    )  # fmt: skip
    assert code == 0
    printed = capsys.readouterr().out
    assert "env-q" in printed
    shortest = shortest_path_length(load_maze("lab-6x6-6"))
    assert f"shortest path {shortest}" in printed
    summary = json.loads((out / "summary.json").read_text())
    assert summary["maze"] == "lab-6x6-6"
    assert summary["shortest_path"] == shortest
    assert (summary["seeds"], summary["trials"]) == (3, 40)
    assert set(summary["learners"]) == {"q", "dyna", "env-q"}
    for name, entry in summary["learners"].items():
        assert set(entry) >= REQUIRED, f"{name} lacks {REQUIRED - set(entry)}"
    rows = list(csv.DictReader((out / "runs.csv").open()))
    assert len(rows) == 9
    assert (out / "curves.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_pool_and_single_process_give_the_same_runs() -> None:
    config = SimulationConfig(
        maze="lab-6x6-12", learners=("q", "fast-q-lambda"), seeds=3, trials=30
    )
    serial = run_simulation(config, jobs=1)
    pooled = run_simulation(config, jobs=2)
    assert [(r.learner, r.seed, r.total_steps, r.steps_per_trial) for r in serial] == [
        (r.learner, r.seed, r.total_steps, r.steps_per_trial) for r in pooled
    ]


def test_common_random_numbers_same_seed_same_stream() -> None:
    """Seed k gives every learner the same stream: with Q = 0 and no reward before the goal
    no learner's values change in the first trial, so every one walks the same random walk
    (same length) — and another seed walks another."""
    learners = ("q", "dyna", "q-lambda", "fast-q-lambda", "watkins-q-lambda")
    config = SimulationConfig(maze="lab-15x15", learners=learners, seeds=1, trials=1)
    for seed in (5, 6):
        first = {name: run_one(config, name, seed).steps_per_trial[0] for name in learners}
        assert len(set(first.values())) == 1, f"seed {seed}: first trials differ: {first}"
    assert run_one(config, "q", 5).steps_per_trial != run_one(config, "q", 6).steps_per_trial


def test_overrides_and_preset_reach_the_learners() -> None:
    config = SimulationConfig(learners=("q-lambda", "q"), preset="tuned", overrides={"lam": 0.7})
    assert config.learner_params("q-lambda")["lam"] == 0.7
    assert "lam" not in config.learner_params("q")
    assert config.learner_params("q")["q0"] == 100.0
    assert config.schedule("q").floor == 0.01


def test_exploration_floor_matches_a_monte_carlo_estimate() -> None:
    import numpy as np

    maze = load_maze("lab-6x6-6")
    world = FastGrid(maze)
    from mazelab.maze.graph import distance_field

    dist = distance_field(maze)
    rng = np.random.default_rng(0)
    eps, lengths = 0.3, []
    for _ in range(4000):
        state, steps = world.start, 0
        while True:
            cell = maze.cell(state)
            if rng.random() < eps:
                action = int(rng.integers(4))
            else:
                best = [
                    a
                    for a in range(4)
                    if dist[maze.cell(world.next_state[state][a])] == dist[cell] - 1
                ]
                action = best[int(rng.integers(len(best)))]
            state, _, terminated, _ = world.step(state, action)
            steps += 1
            if terminated:
                break
        lengths.append(steps)
    analytic = expected_steps_to_goal(maze, eps)
    assert abs(np.mean(lengths) - analytic) < 3 * np.std(lengths) / np.sqrt(len(lengths))


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--learners", "q,sarsa"], "field '--learners': unknown learner 'sarsa'"),
        (["--maze", "nowhere"], "field '--maze': unknown maze 'nowhere'"),
        (["--epsilon-start", "2"], "field 'epsilon': epsilon start 2.0 is out of range"),
        (["--save-learners", "--alpha", "5"], "q: alpha 5.0 is out of range"),
        (["--traces", "dutch", "--learners", "q-lambda"], "traces 'dutch' is unknown"),
    ],
)
def test_bad_input_is_one_line(
    argv: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(["simulate", "--trials", "2", "--seeds", "1", "--out", str(tmp_path / "x"), *argv])
    assert code == 2
    err = capsys.readouterr().err
    assert message in err
    assert err.count("\n") == 1
    assert not (tmp_path / "x").exists(), "nothing is written on bad input"


@pytest.mark.parametrize("preset", ["paper", "tuned", "lab"])
def test_every_dyna_learner_plans_under_every_preset(preset: str) -> None:
    world = FastGrid(load_maze("lab-6x6-6"))
    chosen = get_preset(preset)
    for name in ("dyna", "env-dyna"):
        learner = make_learner(name, world.n_states, 4, make_rng(0, "learner"),
                               chosen.params_for(name))  # fmt: skip
        eps = chosen.epsilon_for(name)
        run_trials(learner, world, EpsilonSchedule(eps["start"], eps["step"], eps["floor"]), 10)
        dyna = getattr(learner, "inner", learner)
        assert isinstance(dyna, Dyna)
        assert dyna.planning_updates > 0, f"{name} under preset {preset!r} never planned"


@pytest.mark.parametrize(
    ("maze", "trials", "compared"),
    [("dyna-18x12", 1000, True), ("dyna-18x12", 50, False), ("lab-6x6-6", 1000, False)],
)
def test_paper_figures_only_beside_the_papers_own_setting(
    maze: str, trials: int, compared: bool
) -> None:
    config = SimulationConfig(maze=maze, learners=("q", "dyna"), seeds=1, trials=trials)
    summary = summarize(config, run_simulation(config))
    has_paper = {name: "paper" in entry for name, entry in summary["learners"].items()}
    assert has_paper == {"q": compared, "dyna": compared}, (
        f"{maze} with {trials} trials: paper figures on {has_paper}"
    )


@pytest.mark.parametrize("flag", ["--jobs"])
def test_counts_below_one_are_refused(flag: str, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_info:
        main(["simulate", flag, "0"])
    assert exit_info.value.code == 2
    assert f"argument {flag}: 0 (allowed: 1 or more)" in capsys.readouterr().err


def test_simulate_never_writes_over_a_folder(tmp_path: Path) -> None:
    out = tmp_path / "sim"
    out.mkdir()
    (out / "summary.json").write_text("{}")
    with pytest.raises(ConfigError, match=r"is not empty \(allowed: a new or empty folder\)"):
        main(["--debug", "simulate", "--learners", "q", "--seeds", "1", "--trials", "2",
              "--maze", "lab-6x6-6", "--out", str(out)])  # fmt: skip
    assert (out / "summary.json").read_text() == "{}", "nothing already written is lost"


def test_one_seed_prints_no_interval(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["simulate", "--maze", "lab-6x6-6", "--learners", "q", "--seeds", "1", "--trials",
            "3", "--out", str(tmp_path / "one")]  # fmt: skip
    assert main(argv) == 0
    row = next(line for line in capsys.readouterr().out.splitlines() if line.startswith("q "))
    assert "± " in row, row
    assert row.split("± ")[1].split()[0] == "n/a", f"one seed printed an interval: {row}"


@pytest.mark.slow  # a process of its own, stopped by SIGINT as Ctrl-C stops it
def test_ctrl_c_says_how_far_it_got_and_that_nothing_was_kept(tmp_path: Path) -> None:
    out = tmp_path / "sim"
    argv = ["simulate", "--maze", "lab-15x15", "--learners", "all", "--seeds", "20",
            "--trials", "1000", "--out", str(out)]  # fmt: skip
    # Ctrl-C's handler set in the child itself: a parent started in the background (CI)
    # hands its children SIGINT ignored
    child = (
        "import signal, sys; signal.signal(signal.SIGINT, signal.default_int_handler); "
        f"from mazelab.cli.main import main; sys.exit(main({argv!r}))"
    )
    process = subprocess.Popen(
        [sys.executable, "-c", child], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True
    )
    time.sleep(4.0)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130, err
    last = err.strip().splitlines()[-1]
    assert re.fullmatch(
        r"mazelab: interrupted: after \d+ of 140 runs; simulate writes its results once every "
        r"run is done: nothing was kept",
        last,
    ), last
    assert not out.exists()


def test_the_table_says_why_a_learner_is_below_the_exploration_floor() -> None:
    config = SimulationConfig(maze="lab-6x6-6", learners=("q", "env-dyna"), seeds=2, trials=10)
    table = format_table(summarize(config, run_simulation(config)))
    below = [line for line in table.splitlines() if line.startswith("below the floor:")]
    assert below == [
        "below the floor: env-dyna (the floor is plain ε-greedy's; environmental information "
        "rules out bumps, back-steps and revisits that it still makes)"
    ], table
