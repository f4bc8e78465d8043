"""`mazelab study faults`: a lab's faults one at a time, over mazes, learners and seeds."""

from __future__ import annotations

import argparse
from typing import Any

from mazelab.cli.lists import (
    add_list_option,
    list_items,
    non_negative_int,
    options_named,
    positive_int,
    seed_int,
)
from mazelab.cli.simulate import parse_learners
from mazelab.errors import ConfigError
from mazelab.simulation.presets import PRESETS

FAULTS_HELP = (
    "faults, each NAME or NAME=SIZE: none; drift=0.03 (servo gain difference); "
    "line-miss=0.05 (a tape crossing unseen); byte-loss=0.05 (the radio); rough=2 (rough "
    "cubes, noise times 2); reboots=0.03 (power cycles); camera=webcam (a camera profile); "
    "several at once joined by + (camera=webcam+drift=0.02)"
)


def register_faults(kinds: Any, add_execution_options: Any) -> None:
    """Add `study faults` to the study's subcommands."""
    f = kinds.add_parser("faults", help="how runs cope with a lab's faults, one at a time")
    add_list_option(f, "--mazes", "lab-6x6-6,lab-6x6-12", "bundled names or YAML paths")
    add_list_option(f, "--learners", "q,dyna,fast-q-lambda,env-q", "learner names")
    add_list_option(f, "--faults", "none,drift,line-miss,byte-loss,rough", FAULTS_HELP)
    f.add_argument(
        "--seeds", type=positive_int, default=2, help="seeds of each setting (%(default)s)"
    )
    f.add_argument("--first-seed", type=seed_int, default=0, help="the first seed (%(default)s)")
    f.add_argument(
        "--trials", type=positive_int, default=10, help="trials of each run (%(default)s)"
    )
    f.add_argument(
        "--preset", default="lab", choices=sorted(PRESETS), help="learner parameters (%(default)s)"
    )
    f.add_argument(
        "--interventions", type=non_negative_int, default=3,
        help="times a run's lab assistant may lift the robot (%(default)s; 0: as on the real "
        "robot, whose run then stops)",
    )  # fmt: skip
    add_execution_options(f, "pieces")
    f.set_defaults(handler=_faults)


def _faults(args: argparse.Namespace) -> int:
    from mazelab.cli.study import run_and_report
    from mazelab.study.fault_study import FaultStudy, run_faults
    from mazelab.study.faults import parse_fault

    fields = ("seeds", "first_seed", "trials", "preset", "interventions")
    with options_named(fields):
        mazes = list_items(args.mazes)
        if not mazes:
            raise ConfigError("--mazes", "none given", allowed="bundled names or YAML paths")
        study = FaultStudy(
            mazes=mazes, learners=parse_learners(args.learners),
            faults=tuple(parse_fault(item) for item in list_items(args.faults)),
            seeds=args.seeds, first_seed=args.first_seed, trials=args.trials,
            preset=args.preset, interventions=args.interventions,
        )  # fmt: skip
    return run_and_report(run_faults, study, args, "runs", "summary.json, faults.png")
