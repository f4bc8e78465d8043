"""The paper's lab run on the twin, headless: wall seconds, simulated seconds and the host's
own time per step, against the same learner and seed on the grid (no robot) in the same
process. Run: python -m bench.run [--maze lab-15x15] [--trials 25] [--seed 0] [--quick]"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path
from typing import Any

from bench.common import machine
from mazelab.runs.config import RunConfig
from mazelab.runs.run import start_run
from mazelab.simulation.simulate import SimulationConfig, run_one

WALL_TARGET_S = 60.0
HOST_TARGET_MS = 1.0


def twin_run(maze: str, trials: int, seed: int, fsync: bool) -> dict[str, Any]:
    """One `mazelab run` on the twin (vision on every step) in a scratch folder."""
    with tempfile.TemporaryDirectory() as scratch:
        config = RunConfig(maze=maze, learner="q", trials=trials, seed=seed, fsync=fsync)
        _, summary = start_run(config, Path(scratch) / "run")
    return summary


def main() -> None:
    """Print the figures."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--maze", default="lab-15x15")
    parser.add_argument("--trials", type=int, default=25)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--quick", action="store_true", help="lab-6x6-6 instead")
    args = parser.parse_args()
    maze = "lab-6x6-6" if args.quick else args.maze
    print(f"machine: {machine()}")
    print(f"run: {maze}, Q-learning (lab preset), {args.trials} trials, seed {args.seed}, twin")

    started = time.perf_counter()
    grid = run_one(
        SimulationConfig(maze=maze, learners=("q",), seeds=1, trials=args.trials, preset="lab"),
        "q",
        args.seed,
    )
    grid_s = time.perf_counter() - started
    print(f"baseline, grid env (no robot, no camera): {grid.total_steps} actions in {grid_s:.3f} s")

    for fsync in (True, False):
        s = twin_run(maze, args.trials, args.seed, fsync)
        steps = s["total_actions"] + s["return_moves"]
        same = s["actions_per_trial"] == grid.steps_per_trial
        print(f"\ntwin run, step log fsync {'on' if fsync else 'off'}:")
        print(f"  actions {s['total_actions']} (+{s['return_moves']} return moves, "
              f"{s['corrections']} corrections); same actions as the grid: {same}; "
              f"final path {s['final_path_length']} (shortest {s['shortest_path']})")  # fmt: skip
        print(f"  wall {s['wall_seconds']:.1f} s (target <= {WALL_TARGET_S:.0f} s), "
              f"{s['wall_seconds'] / grid_s:,.0f} x the grid run")  # fmt: skip
        print(f"  simulated {s['sim_seconds']:.0f} s = {s['sim_seconds'] / 3600:.1f} h of robot "
              f"time; real-time factor {s['sim_seconds'] / s['wall_seconds']:.0f} x")  # fmt: skip
        print(f"  physics {s['physics_wall_seconds']:.1f} s, rendering "
              f"{s['render_wall_seconds']:.1f} s, whole robot side "
              f"{s['waited_robot_seconds']:.1f} s; {1e3 * s['wall_seconds'] / steps:.1f} ms "
              f"per command")  # fmt: skip
        print(f"  host {s['host_ms_per_step']:.2f} ms per step (target <= {HOST_TARGET_MS:g} ms)")


if __name__ == "__main__":
    main()
