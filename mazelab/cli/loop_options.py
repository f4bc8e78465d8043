"""`mazelab run`'s limits on the loop: the lab hand, the corrections, checkpoints, a trial's
steps and the link's patience (each a `RunConfig` field; `--trial-step-cap` is
`max_steps_per_trial`)."""

from __future__ import annotations

import argparse

from mazelab.cli.lists import non_negative_int, positive_int
from mazelab.runs.config import RunConfig

# option, its type, its default, its metavar (None: argparse's), its help
LOOP_OPTIONS = (
    ("--interventions", non_negative_int, RunConfig.interventions, None,
     "times a lab assistant may lift the robot back when corrections run out, or set it "
     "square when it refuses every way: on the twin a simulated hand; on the real robot the "
     "person at the terminal, with --ask-for-help (%(default)s)"),
    ("--max-corrections", non_negative_int, RunConfig.max_corrections, "N",
     "commands that try to bring the robot to its cell before a hand is lent, or the run "
     "stops, kept (%(default)s)"),
    ("--trial-step-cap", positive_int, RunConfig.max_steps_per_trial, "STEPS",
     "a trial not at the goal after STEPS learning steps stops the run, kept (config.yaml's "
     "max_steps_per_trial; %(default)s)"),
    ("--link-retries", non_negative_int, RunConfig.link_retries, "N",
     "silent time-outs a command survives before the link is declared down, and the run "
     "stops, kept (%(default)s)"),
    ("--checkpoint-every", positive_int, RunConfig.checkpoint_every, None,
     "learning steps between checkpoints (%(default)s)"),
)  # fmt: skip


def add_loop_options(p: argparse.ArgumentParser) -> None:
    """Add the LOOP_OPTIONS."""
    for flag, kind, default, metavar, text in LOOP_OPTIONS:
        p.add_argument(flag, type=kind, default=default, metavar=metavar, help=text)
