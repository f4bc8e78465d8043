"""Study throughput: runs per minute of a twin study on 1 and 2 workers (target scaling
>= 1.8x) and the executor's overhead per run (target <= 5% of a run on a lab-6x6 maze).
Run: python -m bench.study [--runs 8] [--trials 5]"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

from bench.common import machine
from mazelab.study.executors import LocalPool
from mazelab.study.plan import StudySpec
from mazelab.study.run_study import run_study

SCALING_TARGET = 1.8
OVERHEAD_TARGET = 0.05


def timed_study(spec: StudySpec, jobs: int) -> tuple[float, float, int]:
    """(study wall seconds, summed worker seconds, runs) for a fresh study on `jobs`."""
    with tempfile.TemporaryDirectory() as scratch:
        started = time.perf_counter()
        summary = run_study(spec, Path(scratch), LocalPool(jobs))
        wall = time.perf_counter() - started
        records = [json.loads(p.read_text()) for p in Path(scratch).glob("runs/*/result.json")]
    return wall, sum(r["wall_seconds"] for r in records), int(summary["runs"])


def main() -> None:
    """Print the figures."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--runs", type=int, default=8, help="seeds (one setting, one learner)")
    parser.add_argument("--trials", type=int, default=5)
    args = parser.parse_args()
    spec = StudySpec(
        maze="lab-6x6-6", surfaces=("rough",), learners=("q",), seeds=args.runs,
        trials=args.trials,
    )  # fmt: skip
    print(f"machine: {machine()}")
    print(f"study: lab-6x6-6, rough cubes, Q, {args.runs} runs of {args.trials} trials")
    rates = {}
    for jobs in (1, 2):
        wall, worker_s, runs = timed_study(spec, jobs)
        rates[jobs] = 60 * runs / wall
        per_run = worker_s / runs
        overhead = max(0.0, wall * jobs - worker_s) / runs
        print(f"{jobs} worker(s): {rates[jobs]:.1f} runs/min ({wall:.1f} s wall), a run "
              f"{per_run:.2f} s in its worker; executor overhead {overhead:.3f} s a run = "
              f"{overhead / per_run:.1%} (target <= {OVERHEAD_TARGET:.0%})")  # fmt: skip
    print(f"scaling 1 -> 2 workers: x{rates[2] / rates[1]:.2f} (target >= {SCALING_TARGET})")


if __name__ == "__main__":
    main()
