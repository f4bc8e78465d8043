"""`mazelab reproduce`: the paper's Fig. 5 on the grid and Figs. 7–12 on the twin."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from mazelab.cli.lists import add_list_option, list_items, options_named, positive_int


def register(sub: Any) -> None:
    """Add `reproduce`."""
    p = sub.add_parser("reproduce", help="the paper's experiments, over many seeds")
    p.add_argument(
        "--grid-seeds",
        type=positive_int,
        default=30,
        help="seeds of each learner on the grid (%(default)s)",
    )
    p.add_argument(
        "--grid-trials",
        type=positive_int,
        default=1000,
        help="trials of each grid run (%(default)s)",
    )
    p.add_argument(
        "--twin-seeds", type=positive_int, default=3, help="seeds of each twin figure (%(default)s)"
    )
    p.add_argument(
        "--twin-trials", type=positive_int, default=25, help="trials of each twin run (%(default)s)"
    )
    add_list_option(p, "--mazes", "lab-15x15,lab-6x6-6,lab-6x6-12", "lab mazes for the twin")
    p.add_argument(
        "--jobs", type=positive_int, default=1, help="worker processes, or Ray CPUs (%(default)s)"
    )
    p.add_argument("--ray", default=None, help="'local', 'auto' or a cluster address")
    p.add_argument(
        "--out", type=Path, default=Path("runs/reproduce"),
        help="the folder of every figure and the report (%(default)s; twin runs it holds are kept)",
    )  # fmt: skip
    p.set_defaults(handler=_reproduce)


def _reproduce(args: argparse.Namespace) -> int:
    from mazelab.study.executors import Executor, LocalPool, RayExecutor
    from mazelab.study.reproduce import ReproduceSpec, reproduce

    with options_named((), {"maze": "--mazes"}):
        spec = ReproduceSpec(
            grid_seeds=args.grid_seeds,
            grid_trials=args.grid_trials,
            twin_seeds=args.twin_seeds,
            twin_trials=args.twin_trials,
            mazes=list_items(args.mazes),
            grid_jobs=args.jobs,
        )
    executor: Executor = (
        LocalPool(args.jobs) if args.ray is None else RayExecutor(args.ray, args.jobs)
    )
    try:
        reproduce(spec, args.out, executor, lambda note: print(note, file=sys.stderr, flush=True))
    except KeyboardInterrupt:
        raise KeyboardInterrupt(
            f"the twin runs finished so far are kept in {args.out}: the same command goes on "
            "from them (the grid part runs again)"
        ) from None
    print((args.out / "report.md").read_text(encoding="utf-8"))
    print(f"wrote {args.out}/report.md, summary.json, grid/, twin/ and the figures")
    return 0
