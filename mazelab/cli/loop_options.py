"""`mazelab run`'s limits on the loop: the lab hand, checkpoints, a trial's steps and the
link's patience (each a `RunConfig` field; `--trial-step-cap` is `max_steps_per_trial`)."""

from __future__ import annotations

import argparse

from mazelab.cli.lists import non_negative_int, positive_int
from mazelab.link.client import RetryPolicy
from mazelab.runs.config import RunConfig


def add_loop_options(p: argparse.ArgumentParser) -> None:
    """Add --interventions, --trial-step-cap, --link-retries and --checkpoint-every."""
    p.add_argument(
        "--interventions", type=non_negative_int, default=RunConfig.interventions,
        help="twin: times a lab assistant may lift the robot back when corrections run out, "
        "or set it square when it refuses every way (%(default)s)",
    )  # fmt: skip
    p.add_argument(
        "--trial-step-cap", type=positive_int, default=RunConfig.max_steps_per_trial,
        metavar="STEPS",
        help="a trial not at the goal after STEPS learning steps stops the run, kept "
        "(config.yaml's max_steps_per_trial; %(default)s)",
    )  # fmt: skip
    p.add_argument(
        "--link-retries", type=non_negative_int, default=RetryPolicy.retries, metavar="N",
        help="silent time-outs a command survives before the link is declared down, and the "
        "run stops, kept (%(default)s)",
    )  # fmt: skip
    p.add_argument(
        "--checkpoint-every", type=positive_int, default=RunConfig.checkpoint_every,
        help="learning steps between checkpoints (%(default)s)",
    )  # fmt: skip
