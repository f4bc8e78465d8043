"""Each learner against an oracle, its invariants, and exact checkpoint round trips."""

from __future__ import annotations

import json

import numpy as np
import pytest

from learners import (
    Dyna,
    EnvironmentalInformation,
    EpsilonSchedule,
    QLearning,
    UnknownLearnerError,
    learner_names,
    make_learner,
)
from learners.base import Learner
from mazelab.envs.grid import GridEnv
from mazelab.maze.graph import shortest_path_length
from mazelab.maze.io import load_maze
from mazelab.seeding import make_rng
from mazelab.simulation.fast_grid import FastGrid
from mazelab.simulation.presets import get_preset
from mazelab.simulation.training import greedy_path_length, run_trials
from tests.learners.oracles import q_star


def test_q_learning_converges_to_value_iteration_under_a_fixed_random_policy() -> None:
    env = GridEnv("lab-6x6-6")
    oracle = q_star(env, gamma=0.95)
    learner = QLearning(36, 4, np.random.default_rng(1))
    rng = np.random.default_rng(2)
    start = env.maze.state(env.maze.start)
    free = [s for s in range(36) if env.maze.is_free(env.maze.cell(s))]
    free = [s for s in free if env.maze.cell(s) not in env.maze.goal_cells]
    s = start
    for _ in range(300_000):
        a = int(rng.integers(4))
        ((_, s2, r, terminated),) = env.P[s][a]
        learner.update(s, a, float(r), int(s2), bool(terminated))
        s = int(rng.choice(free)) if terminated else int(s2)
    table = learner.q_table()
    error = max(abs(table[s, a] - oracle[s, a]) for s in free for a in range(4))
    assert error < 1e-6, f"Q-learning is {error:.3g} away from value iteration's Q*"


def test_random_tie_breaking_spreads_choices() -> None:
    learner = QLearning(1, 4, np.random.default_rng(0))
    counts = np.bincount([learner.greedy_action(0) for _ in range(4000)], minlength=4)
    assert counts.min() > 850, f"ties should be broken uniformly, got {counts}"


def test_mask_limits_exploration_and_greed() -> None:
    learner = QLearning(1, 4, np.random.default_rng(0))
    learner.q[0] = [5.0, 1.0, 9.0, 1.0]
    mask = [True, True, False, True]
    assert {learner.act(0, 1.0, mask) for _ in range(200)} == {0, 1, 3}
    assert learner.greedy_action(0, mask) == 0
    with pytest.raises(ValueError, match="allows no action"):
        learner.act(0, 0.1, [False] * 4)


def test_epsilon_schedule_follows_the_paper() -> None:
    schedule = EpsilonSchedule()
    seen = []
    for _ in range(20):
        seen.append(schedule.value)
        schedule.on_trial_end(success=True)
    assert seen[:3] == [0.9, 0.85, 0.8]
    assert seen[16:] == [0.1] * 4
    schedule.on_trial_end(success=False)
    assert schedule.successes == 20


@pytest.mark.slow
def test_dyna_learns_the_optimal_path_for_most_seeds() -> None:
    """With the tuned preset (Q0 100, δ 1, ε 0.5 → 0.01); the paper's δ 10 gets about half."""
    world = FastGrid(load_maze("dyna-18x12"))
    tuned = get_preset("tuned")
    eps = tuned.epsilon_for("dyna")
    optimal = 0
    for seed in range(10):
        learner = make_learner(
            "dyna", world.n_states, 4, make_rng(seed, "learner"), tuned.params_for("dyna")
        )
        run_trials(learner, world, EpsilonSchedule(eps["start"], eps["step"], eps["floor"]), 1000)
        optimal += greedy_path_length(learner, world) == 27
    assert optimal >= 9, f"DYNA found the optimal path in only {optimal} of 10 seeds"


def test_dyna_without_the_direct_update_would_not_learn() -> None:
    """The paper's δ = 10 relies on the direct update; planning alone stalls near the goal."""

    class QueueOnly(Dyna):
        def _q_update(self, pair: tuple[int, int]) -> None:
            if getattr(self, "_planning", False):
                super()._q_update(pair)

        def update(self, *args, **kwargs):  # type: ignore[no-untyped-def]
            self._planning = False
            pair = (args[0], args[1])
            self.model[pair] = (args[3], float(args[2]), bool(args[4]))
            self.predecessors.setdefault(args[3], {})[pair] = None
            self._push(pair, self._priority(pair))
            self._planning = True
            for _ in range(self.planning_steps):
                popped = self._pop()
                if popped is None:
                    break
                self._q_update(popped)
                for before in self.predecessors.get(popped[0], {}):
                    self._push(before, self._priority(before))

    world = FastGrid(load_maze("dyna-18x12"))
    learner = QueueOnly(world.n_states, 4, make_rng(0, "learner"))
    run_trials(learner, world, EpsilonSchedule(), 30)
    reached = int(np.sum(learner.q_table().max(axis=1) > 0))
    assert reached < 60, f"queue-only DYNA spread values to {reached} states"
    direct = Dyna(world.n_states, 4, make_rng(0, "learner"))
    run_trials(direct, world, EpsilonSchedule(), 30)
    assert int(np.sum(direct.q_table().max(axis=1) > 0)) > reached


@pytest.mark.parametrize("dead_end", ["backtrack", "restart"])
def test_environmental_information_never_revisits_a_cell(dead_end: str) -> None:
    world = FastGrid(load_maze("lab-15x15"))
    learner = make_learner(
        "env-q", world.n_states, 4, make_rng(3, "learner"), {"dead_end": dead_end}
    )
    assert isinstance(learner, EnvironmentalInformation)
    schedule = EpsilonSchedule()
    for _ in range(40):
        state, info = world.reset()
        learner.begin_trial(state, info)
        entered = {state}
        backtracking_allowed = dead_end == "backtrack"
        while True:
            allowed_before = learner.allowed_actions(state, info)
            action = learner.act(state, schedule.value, None, info)
            nxt, reward, terminated, info = world.step(state, action)
            assert not info["bumped"], "with IR-style blocked flags it should never bump"
            if nxt in entered:
                assert backtracking_allowed, f"re-entered cell {nxt} with dead_end={dead_end}"
                assert not allowed_before, f"re-entered {nxt} although {allowed_before} were open"
            entered.add(nxt)
            learner.update(state, action, reward, nxt, terminated, info)
            state = nxt
            if terminated or learner.gives_up():
                learner.end_trial()
                schedule.on_trial_end(terminated)
                break


def test_environmental_information_penalises_and_remembers_bumps() -> None:
    learner = EnvironmentalInformation(QLearning(4, 4, np.random.default_rng(0)))
    info = {"next_states": (0, 1, 2, 0), "bumped": True}
    learner.begin_trial(0, {"next_states": (0, 1, 2, 0)})
    learner.update(0, 3, 0.0, 0, False, info)
    assert learner.q_table()[0, 3] == -50.0, "−100 with α 0.5"
    assert 3 not in learner.allowed_actions(0, {"next_states": (3, 1, 2, 3)})


def test_environmental_information_backtracks_over_a_stay_that_was_no_bump() -> None:
    """A step that left the robot where it was without a bump (a time-out) is no move: at a
    dead end after it, the step back goes to the cell it came from, not into the border."""
    corridor = {0: (0, 1, 0, 0), 1: (1, 2, 1, 0)}  # N E S W: a row of cells, N and S border
    learner = EnvironmentalInformation(QLearning(3, 4, np.random.default_rng(0)))
    learner.begin_trial(0, {"next_states": corridor[0]})
    learner.update(0, 1, 0.0, 1, False, {"next_states": corridor[1], "bumped": False})
    learner.update(1, 1, 0.0, 1, False, {"next_states": corridor[1], "bumped": False})  # stay
    dead_end = {"next_states": corridor[1], "blocked": (True, True, True, False)}
    assert learner.act(1, 0.0, None, dead_end) == 3, "the step back should be west, to cell 0"


def test_environmental_information_sweeps_again_once_back_where_its_path_began() -> None:
    """A row of three cells, every one visited and the goal not found (on the twin, a fault
    hid it): backtracked to the start, the attempt forgets the cells visited and sweeps on
    east again, where it used to step back and forth by the start for ever."""
    row = {0: (0, 1, 0, 0), 1: (1, 2, 1, 0), 2: (2, 2, 2, 1)}  # N E S W
    learner = EnvironmentalInformation(QLearning(3, 4, np.random.default_rng(0)))
    learner.begin_trial(0, {"next_states": row[0]})
    for state, action, nxt in ((0, 1, 1), (1, 1, 2), (2, 3, 1), (1, 3, 0)):
        assert learner.act(state, 0.0, None, {"next_states": row[state]}) == action
        learner.update(state, action, 0.0, nxt, False, {"next_states": row[nxt], "bumped": False})
    assert learner.act(0, 0.0, None, {"next_states": row[0]}) == 1, "east again from the start"
    learner.update(0, 1, 0.0, 1, False, {"next_states": row[1], "bumped": False})
    assert learner.act(1, 0.0, None, {"next_states": row[1]}) == 1, (
        "the second sweep should go on east, not back to the start"
    )


def test_unknown_learner_and_parameter_are_named() -> None:
    with pytest.raises(
        UnknownLearnerError, match=r"unknown learner 'sarsa' \(allowed: q, q-lambda"
    ):
        make_learner("sarsa", 4, 4, np.random.default_rng(0))
    with pytest.raises(UnknownLearnerError, match=r"learner 'q' takes no parameter 'lam'"):
        make_learner("q", 4, 4, np.random.default_rng(0), {"lam": 0.5})
    with pytest.raises(ValueError, match=r"traces 'dutch' is unknown"):
        make_learner("q-lambda", 4, 4, np.random.default_rng(0), {"traces": "dutch"})


def _train(learner: Learner, world: FastGrid, trials: int, schedule: EpsilonSchedule) -> None:
    run_trials(learner, world, schedule, trials)


@pytest.mark.parametrize("name", learner_names())
def test_same_seed_same_run(name: str) -> None:
    world = FastGrid(load_maze("lab-6x6-12"))
    tables = []
    for _ in range(2):
        learner = make_learner(name, world.n_states, 4, make_rng(9, "learner"))
        _train(learner, world, 30, EpsilonSchedule())
        tables.append(learner.q_table())
    assert np.array_equal(tables[0], tables[1]), f"{name}: same seed gave different Q tables"


@pytest.mark.parametrize("name", learner_names())
def test_state_dict_round_trip_continues_identically(name: str) -> None:
    """Checkpoint mid-trial, through JSON, into a fresh learner: both continue bit for bit."""
    world = FastGrid(load_maze("lab-6x6-12"))
    learner = make_learner(name, world.n_states, 4, make_rng(4, "learner"))
    schedule = EpsilonSchedule()
    _train(learner, world, 12, schedule)
    state, info = world.reset()
    learner.begin_trial(state, info)
    for _ in range(7):  # part of a trial, so traces, paths and queues are live
        action = learner.act(state, schedule.value, None, info)
        nxt, reward, terminated, info = world.step(state, action)
        learner.update(state, action, reward, nxt, terminated, info)
        state = nxt
        if terminated:
            break
    saved = json.loads(json.dumps(learner.state_dict()))
    clone = make_learner(name, world.n_states, 4, make_rng(999, "other"))
    clone.load_state_dict(saved)
    for agent in (learner, clone):
        s, inf = state, info
        for _ in range(300):
            a = agent.act(s, 0.3, None, inf)
            n, r, t, inf = world.step(s, a)
            agent.update(s, a, r, n, t, inf)
            s = n
            if t or agent.gives_up():
                agent.end_trial()
                s, inf = world.reset()
                agent.begin_trial(s, inf)
    assert np.array_equal(learner.q_table(), clone.q_table()), f"{name}: resumed copy diverged"
    assert json.dumps(learner.state_dict()) == json.dumps(clone.state_dict())


@pytest.mark.parametrize("name", learner_names())
def test_every_learner_finds_a_path_on_the_paper_maze(name: str) -> None:
    maze = load_maze("dyna-18x12")
    world = FastGrid(maze)
    learner = make_learner(name, world.n_states, 4, make_rng(0, "learner"))
    stats = run_trials(learner, world, EpsilonSchedule(), 300)
    assert len(stats.steps_per_trial) == 300
    assert np.mean(stats.steps_per_trial[-50:]) < 3 * shortest_path_length(maze), (
        f"{name}: late trials still take {np.mean(stats.steps_per_trial[-50:]):.0f} steps"
    )


@pytest.mark.parametrize(
    ("name", "parts"),
    [
        ("q", ("Q table",)),
        ("q-lambda", ("Q table",)),
        ("dyna", ("Q table", "model")),
        ("env-q", ("Q table", "bump memory")),
        ("env-dyna", ("Q table", "model", "bump memory")),
    ],
)
def test_a_learner_names_the_parts_of_its_state(name: str, parts: tuple[str, ...]) -> None:
    learner = make_learner(name, 9, 4, np.random.default_rng(0))
    assert learner.state_parts() == parts


def test_only_the_bump_memory_belongs_to_one_layout() -> None:
    env = make_learner("env-dyna", 9, 4, np.random.default_rng(0))
    assert isinstance(env, EnvironmentalInformation)
    env.known_blocked = {3: {0, 2}}
    assert env.forget_layout() == ("bump memory",)
    assert env.known_blocked == {}, "the bumps were made among other obstacles"
    assert make_learner("dyna", 9, 4, np.random.default_rng(0)).forget_layout() == ()
