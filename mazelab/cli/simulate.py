"""`mazelab simulate`: the learner table on the grid over many seeds (the paper's Fig. 5)."""

from __future__ import annotations

import argparse
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from learners.registry import LEARNERS, learner_names
from mazelab.cli.lists import (
    add_list_option,
    add_maze_option,
    finite_float,
    list_items,
    non_negative_int,
    options_named,
    positive_int,
    seed_int,
)
from mazelab.errors import ConfigError
from mazelab.progress import Progress
from mazelab.runs.folder import fresh_folder
from mazelab.simulation.presets import PRESETS
from mazelab.simulation.simulate import (
    RunResult,
    SimulationConfig,
    check_simulation,
    run_simulation,
    summarize,
)

OVERRIDES: dict[str, Callable[[str], Any]] = {
    "alpha": finite_float,
    "gamma": finite_float,
    "lam": finite_float,
    "q0": finite_float,
    "delta": finite_float,
    "planning_steps": non_negative_int,
    "trace_threshold": finite_float,
    "rescale_threshold": finite_float,
    "drop_threshold": finite_float,
    "traces": str,
    "bump_penalty": finite_float,
    "dead_end": str,
    "max_steps_per_trial": positive_int,
    "epsilon_start": finite_float,
    "epsilon_step": finite_float,
    "epsilon_floor": finite_float,
}
SIMULATION_OPTIONS = frozenset({"maze", "learners", "seeds", "trials", "preset", "first_seed"})
_METAVARS = {finite_float: "FLOAT", non_negative_int: "INT", positive_int: "INT", str: "STR"}


OVERRIDE_HELP = {
    "alpha": "learning rate (paper 0.5)",
    "gamma": "discount (paper 0.95)",
    "lam": "λ of the Q(λ) learners (paper 0.9)",
    "q0": "initial Q values (paper 0; lab preset 100)",
    "delta": "DYNA's queue threshold (paper 10)",
    "planning_steps": "DYNA's planning updates a step (paper 10)",
    "trace_threshold": "Q(λ)'s trace cut-off (paper 1e-4)",
    "rescale_threshold": "fast Q(λ)'s φ^t rescaling point (1e-6)",
    "drop_threshold": "fast Q(λ)'s trace drop point (1e-4)",
    "traces": "accumulating or replacing",
    "bump_penalty": "environmental information's bump reward, negated (paper 100)",
    "dead_end": "environmental information at a dead end: backtrack or restart",
    "max_steps_per_trial": "a trial's step cap (environmental information)",
    "epsilon_start": "ε at the start (paper 0.9)",
    "epsilon_step": "ε decrease per path found (paper 0.05)",
    "epsilon_floor": "ε's floor (paper 0.1)",
}


def add_override_options(parser: argparse.ArgumentParser) -> None:
    """Learner parameter overrides (--alpha, --lam, ...), applied where a learner takes them."""
    group = parser.add_argument_group(
        "learner parameters (default: the preset's; `mazelab simulate --help` lists the presets)"
    )
    for name, kind in OVERRIDES.items():
        group.add_argument(
            f"--{name.replace('_', '-')}", dest=name, type=kind, default=None,
            help=OVERRIDE_HELP.get(name, "a learner parameter"), metavar=_METAVARS[kind],
        )  # fmt: skip


def collect_overrides(args: argparse.Namespace) -> dict[str, Any]:
    """The overrides given on the command line."""
    return {k: getattr(args, k) for k in OVERRIDES if getattr(args, k, None) is not None}


def check_overrides_apply(learners: Sequence[str], overrides: Mapping[str, Any]) -> None:
    """A ConfigError naming the option if a learner parameter given is taken by none of
    `learners` (it would be ignored without a word); ε's are taken by every learner."""
    taken = {name for learner in learners for name in LEARNERS[learner].parameters()}
    for name in overrides:
        if not name.startswith("epsilon_") and name not in taken:
            names = ", ".join(learners)
            who = (
                f"{names} does not take this parameter"
                if len(learners) == 1
                else f"none of {names} takes this parameter"
            )
            options = ", ".join(f"--{k.replace('_', '-')}" for k in OVERRIDES if k in taken)
            raise ConfigError(
                f"--{name.replace('_', '-')}", who,
                allowed=f"for {names}: {options} and the --epsilon-* schedule",
            )  # fmt: skip


def parse_learners(values: str | Sequence[str]) -> tuple[str, ...]:
    """'all' or registered names, separated by commas or spaces."""
    names = list_items(values)
    if names == ("all",):
        return tuple(learner_names())
    for n in names:
        if n not in learner_names():
            raise ConfigError(
                "--learners", f"unknown learner {n!r}", allowed=", ".join(learner_names())
            )
    return names


def register(sub: Any) -> None:
    """Add the `simulate` command."""
    p = sub.add_parser("simulate", help="learners x seeds on the grid maze (paper Fig. 5)")
    add_maze_option(p, "dyna-18x12")
    add_list_option(
        p, "--learners", "all", f"'all' or names, commas or spaces: {', '.join(learner_names())}"
    )
    p.add_argument("--seeds", type=positive_int, default=30, help="seeds (%(default)s)")
    p.add_argument("--first-seed", type=seed_int, default=0, help="the first seed (%(default)s)")
    p.add_argument("--trials", type=positive_int, default=1000, help="trials a run (%(default)s)")
    p.add_argument("--jobs", type=positive_int, default=1, help="worker processes (%(default)s)")
    p.add_argument("--preset", default="paper", choices=sorted(PRESETS), help="(%(default)s)")
    p.add_argument(
        "--out", type=Path, default=None, help="a new folder (default runs/<time>-simulate-<maze>)"
    )
    p.add_argument(
        "--save-learners", action="store_true",
        help="write each learner's state to OUT/learners/<learner>-seed<k>.json (for --init-from)",
    )  # fmt: skip
    add_override_options(p)
    p.set_defaults(handler=_simulate)


def _simulate(args: argparse.Namespace) -> int:
    out = fresh_folder(args.out, Path("runs"), f"simulate-{Path(args.maze).stem}")
    saved = out / "learners" if args.save_learners else None
    with options_named(SIMULATION_OPTIONS):
        config = SimulationConfig(
            maze=args.maze,
            learners=parse_learners(args.learners),
            seeds=args.seeds,
            trials=args.trials,
            preset=args.preset,
            overrides=collect_overrides(args),
            first_seed=args.first_seed,
            save_learners=None if saved is None else str(saved),
        )
        check_overrides_apply(config.learners, config.overrides)
        check_simulation(config)  # before the folder is made: a refusal leaves nothing
    progress = Progress(len(config.learners) * config.seeds, "simulate")

    def on_result(result: RunResult) -> None:
        progress.advance(f"{result.learner} seed {result.seed}")

    if saved is not None:
        saved.mkdir(parents=True)
    try:
        results = run_simulation(config, jobs=args.jobs, on_result=on_result)
    except KeyboardInterrupt:
        progress.close()
        kept = f"the learners saved so far are in {saved}" if saved is not None else (
            "simulate writes its results once every run is done: nothing was kept"
        )  # fmt: skip
        raise KeyboardInterrupt(f"after {progress.done} of {progress.total} runs; {kept}") from None
    progress.close()
    summary = summarize(config, results)
    from mazelab.simulation.report import format_table, write_outputs  # matplotlib: late

    paths = write_outputs(out, config, results, summary)
    print(format_table(summary))
    print("wrote " + ", ".join(str(p) for p in paths))
    return 0
