"""The README's first command on the twin, headless, against its physics floor: the whole
run's wall time over the bare `stepSimulation` time of the same number of physics steps,
measured in the same process — in short chunks between the run's steps, on a second copy of
the scene, so that floor and run see the machine's same load (its time is taken off the
run's), and before and after the run; the host's own time per step on three mazes; the cost of
making a command's intent durable (what the real robot pays, the twin does not).
Run: python -m bench.run [--maze lab-15x15] [--learner env-dyna] [--trials 10] [--quick]"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from bench.common import best_of, machine
from mazelab.interface.state import LoopState
from mazelab.maze.io import load_maze
from mazelab.runs.config import RunConfig
from mazelab.runs.folder import StepLog
from mazelab.runs.launch import start_run
from mazelab.runs.run import Progress
from mazelab.runs.summary import RunSummary
from mazelab.simulation.simulate import SimulationConfig, run_one
from twin._pybullet import p
from twin.world import TwinConfig, TwinWorld

WALL_TARGET_S = 60.0
FLOOR_TARGET = 1.3
HOST_TARGET_MS = 1.0
HOST_MAZES = ("lab-15x15", "lab-6x6-6", "lab-6x6-12")


class FloorSampler:
    """Bare stepSimulation calls on a second copy of the scene (the robot at rest), `chunk`
    at a time after every `every` learning steps of a run: the floor at the load of the
    moment. `spent_s` is all the time it took (to take off the run's)."""

    def __init__(self, maze: str, every: int = 10, chunk: int = 200) -> None:
        self.world = TwinWorld(load_maze(maze), TwinConfig(seed=0))
        self.every, self.chunk = every, chunk
        self.steps_seen = self.calls = 0
        self.bare_s = self.spent_s = 0.0

    def __call__(self, state: LoopState, trials: int) -> None:
        """A run's progress hook: a chunk of bare calls every `every` steps."""
        started = time.perf_counter()
        self.steps_seen += 1
        if self.steps_seen % self.every == 0:
            client = self.world.client
            timed = time.perf_counter()
            for _ in range(self.chunk):
                p.stepSimulation(physicsClientId=client)
            self.bare_s += time.perf_counter() - timed
            self.calls += self.chunk
        self.spent_s += time.perf_counter() - started

    def call_s(self) -> float:
        """Mean wall time of one bare call over the chunks."""
        return self.bare_s / max(self.calls, 1)

    def close(self) -> None:
        """Disconnect the second scene."""
        self.world.close()


def twin_run(
    maze: str, learner: str, trials: int, seed: int, progress: Progress | None = None
) -> RunSummary:
    """One `mazelab run` on the twin (vision on every step) in a scratch folder."""
    with tempfile.TemporaryDirectory() as scratch:
        config = RunConfig(maze=maze, learner=learner, trials=trials, seed=seed)
        _, summary = start_run(config, Path(scratch) / "run", progress)
    return summary


def bare_step_s(maze: str, turning: bool = False, chunk: int = 2000) -> float:
    """Wall time of one bare stepSimulation call on the same scene (best of three chunks):
    the robot at rest, or `turning` in place at the firmware's turn command (its wheels
    rolling on the floor, as during a move)."""
    world = TwinWorld(load_maze(maze), TwinConfig(seed=0))
    try:
        client = world.client
        if turning:
            command = world.params.firmware.turn_command
            world.robot.set_commands(command, -command)
            for _ in range(20):
                world.step()
        chunk_s, _ = best_of(
            3, lambda: [p.stepSimulation(physicsClientId=client) for _ in range(chunk)]
        )
        return chunk_s / chunk
    finally:
        world.close()


def fsync_ms(records: int = 200) -> float:
    """Milliseconds to append one intent record durably (the real robot's cost per command)."""
    with tempfile.TemporaryDirectory() as scratch:
        log = StepLog(Path(scratch) / "steps.jsonl", fsync=True)
        started = time.perf_counter()
        for k in range(records):
            log.append({"kind": "intent", "step": k, "cell": [1, 2], "move": "N"})
        elapsed = time.perf_counter() - started
        log.close()
    return 1e3 * elapsed / records


def host_line(summary: RunSummary) -> str:
    """The host's ms per learning step, finding the robot in the frames and the rest apart,
    and per move (the return to the start and corrections move and look too)."""
    host, vision = summary["host_ms_per_step"], summary["vision_ms_per_step"]
    steps = summary["total_actions"]
    moves = steps + summary["return_moves"] + summary["corrections"] + 2 * summary["recentres"]
    return (
        f"{host:.2f} ms per step: vision {vision:.2f}, the rest {host - vision:.2f}; "
        f"{host * steps / moves:.2f} ms per move ({moves / steps:.2f} moves a step)"
    )


def main() -> None:
    """Print the figures."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--maze", default="lab-15x15")
    parser.add_argument("--learner", default="env-dyna")
    parser.add_argument("--trials", type=int, default=10)  # the README's first command
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--quick", action="store_true", help="lab-6x6-6, host time on it only")
    args = parser.parse_args()
    maze = "lab-6x6-6" if args.quick else args.maze
    print(f"machine: {machine()}")
    print(f"run: {maze}, {args.learner} (lab preset), {args.trials} trials, seed {args.seed}")
    grid = run_one(
        SimulationConfig(
            maze=maze, learners=(args.learner,), seeds=1, trials=args.trials, preset="lab"
        ),
        args.learner,
        args.seed,
    )
    # the bare step's cost before and after the run: on a machine whose load changes, the
    # floor is their mean, and their gap says how far to trust it
    before_s = bare_step_s(maze), bare_step_s(maze, turning=True)
    sampler = FloorSampler(maze)
    try:
        s = twin_run(maze, args.learner, args.trials, args.seed, sampler)
    finally:
        sampler.close()
    after_s = bare_step_s(maze), bare_step_s(maze, turning=True)
    steps = s["physics_steps"]
    wall = s["wall_seconds"] - sampler.spent_s  # the run's own time
    s["host_ms_per_step"] -= 1e3 * sampler.spent_s / s["total_actions"]  # inside the loop
    floor_s = steps * sampler.call_s()
    around_s, moving_s = (steps * (b + a) / 2 for b, a in zip(before_s, after_s, strict=True))
    print(f"  actions {s['total_actions']} (+{s['return_moves']} return moves, "
          f"{s['corrections']} corrections); the grid run's actions: "
          f"{s['actions_per_trial'] == grid.steps_per_trial}; final path "
          f"{s['final_path_length']} (shortest {s['shortest_path']})")  # fmt: skip
    sim_s = s["sim_seconds"] or 0.0  # the twin's clock (None only on the real robot)
    hours, factor = sim_s / 3600, sim_s / wall
    print(f"  wall {wall:.1f} s (target <= {WALL_TARGET_S:.0f} s; the floor's chunks, "
          f"{sampler.spent_s:.1f} s, taken off); simulated {hours:.2f} h, "
          f"real-time factor {factor:.0f} x")  # fmt: skip
    print(f"  physics floor: {steps} bare stepSimulation calls take {floor_s:.1f} s at "
          f"{1e6 * sampler.call_s():.0f} us a call, timed in {sampler.calls} calls between the "
          f"run's steps; the run takes x{wall / floor_s:.2f} of that "
          f"(target <= x{FLOOR_TARGET})")  # fmt: skip
    print(f"  timed around the run instead: {1e6 * before_s[0]:.0f} us a call before it, "
          f"{1e6 * after_s[0]:.0f} after, floor {around_s:.1f} s (x{wall / around_s:.2f}); "
          f"with the robot turning in place {moving_s:.1f} s (x{wall / moving_s:.2f})")  # fmt: skip
    print(f"  inside the run its own physics calls took {s['physics_wall_seconds']:.1f} s "
          f"(x{wall / s['physics_wall_seconds']:.2f})")  # fmt: skip
    other = wall - s["physics_wall_seconds"] - s["render_wall_seconds"]
    print(f"  where the wall time went: physics step calls {s['physics_wall_seconds']:.1f} s, "
          f"rendering {s['render_wall_seconds']:.1f} s, the rest (firmware core, sensors, "
          f"link, host) {other:.1f} s")  # fmt: skip
    # what the ratio would be if the twin's own per-tick work cost nothing: the part of the
    # target no faster firmware core, sensor or link can reach
    free_s = (
        s["physics_wall_seconds"]
        + s["render_wall_seconds"]
        + 1e-3 * s["host_ms_per_step"] * s["total_actions"]
    )
    print(f"  with the twin's own work free (firmware core, sensors, link): its physics "
          f"calls, rendering and host alone {free_s:.1f} s, x{free_s / floor_s:.2f} of the "
          "floor")  # fmt: skip
    print(f"  host {host_line(s)} (target <= {HOST_TARGET_MS:g} ms); the disk's fsyncs "
          f"(checkpoints) {s['fsync_ms_per_step']:.2f} ms more")  # fmt: skip
    for other_maze in () if args.quick else HOST_MAZES[1:]:
        o = twin_run(other_maze, args.learner, 10, args.seed)
        print(f"  host on {other_maze} (10 trials): {host_line(o)} "
              f"(+ fsyncs {o['fsync_ms_per_step']:.2f} ms)")  # fmt: skip
    print(f"durable intent record (the real robot, before each command): {fsync_ms():.2f} ms")


if __name__ == "__main__":
    main()
