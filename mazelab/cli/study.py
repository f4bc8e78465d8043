"""`mazelab study surfaces`, `transfer`, `camera` and `faults`: many twin runs compared with
statistics."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path
from typing import Any

from mazelab.cli.lists import (
    add_list_option,
    add_maze_option,
    add_noise_scale_option,
    finite_float,
    list_items,
    options_named,
    positive_int,
    seed_int,
)
from mazelab.cli.simulate import parse_learners
from mazelab.cli.study_faults import register_faults
from mazelab.errors import ConfigError
from mazelab.progress import Progress
from mazelab.simulation.presets import PRESETS

# the settings each study takes from an option of the same name
STUDY_OPTIONS = ("maze", "learners", "seeds", "first_seed", "trials", "preset", "camera_profile")


def register(sub: Any) -> None:
    """Add `study surfaces`, `study transfer`, `study camera` and `study faults`."""
    study = sub.add_parser("study", help="many twin runs compared with statistics")
    kinds = study.add_subparsers(dest="kind", required=True, parser_class=type(study))
    p = kinds.add_parser("surfaces", help="smooth, rough and mixed obstacles; roughness scale")
    _add_study_options(p, seeds=5)
    add_list_option(
        p, "--surfaces", "smooth,rough,mixed", "obstacle surfaces: smooth, rough, mixed"
    )
    add_list_option(p, "--roughness-scales", "1", "roughness scales for rough cubes")
    add_list_option(p, "--learners", "q", "learner names")
    p.add_argument(
        "--trials", type=positive_int, default=25, help="trials of each run (%(default)s)"
    )
    add_noise_scale_option(p)
    p.add_argument(
        "--probe-readings",
        type=positive_int,
        default=200,
        help="IR readings per distance (%(default)s)",
    )
    _add_camera_profile_option(p, "run")
    _add_execution_options(p, "runs")
    p.set_defaults(handler=_surfaces)
    t = kinds.add_parser(
        "transfer", help="what pretraining buys a run on a maze with moved obstacles"
    )
    _add_study_options(t, seeds=10)
    add_list_option(t, "--learners", "q,dyna,env-dyna", "learner names")
    add_list_option(t, "--moved", "0,2,5", "obstacles moved (at most the maze's obstacles)")
    t.add_argument("--pretrain", choices=["grid", "twin"], default="grid", help="(%(default)s)")
    t.add_argument(
        "--pretrain-trials", type=positive_int, default=25,
        help="trials of each pretraining (%(default)s)",
    )  # fmt: skip
    t.add_argument(
        "--trials", type=positive_int, default=25, help="trials of each twin run (%(default)s)"
    )
    _add_camera_profile_option(t, "twin run")
    _add_execution_options(t, "runs")
    t.set_defaults(handler=_transfer)
    c = kinds.add_parser("camera", help="what a lab camera's flaws cost the vision and learning")
    # the 15x15 maze: through `poor` the 6x6 ones are too few pixels a cell to calibrate
    _add_study_options(c, seeds=5, maze="lab-15x15")
    add_list_option(c, "--profiles", "ideal,webcam,poor", "camera profiles (names or .yaml)")
    c.add_argument("--learner", default="env-dyna", help="(%(default)s)")
    c.add_argument(
        "--trials", type=positive_int, default=10, help="trials of each run (%(default)s)"
    )
    c.add_argument(
        "--walk", type=positive_int, default=200, help="moves of each seed's walk (%(default)s)"
    )
    _add_execution_options(c, "pieces")
    c.set_defaults(handler=_camera)
    register_faults(kinds, _add_execution_options)


def _add_study_options(p: argparse.ArgumentParser, seeds: int, maze: str = "lab-6x6-6") -> None:
    """What every study takes first: the maze, its seeds and the learners' preset."""
    add_maze_option(p, maze)
    p.add_argument(
        "--seeds", type=positive_int, default=seeds, help="seeds of each setting (%(default)s)"
    )
    p.add_argument("--first-seed", type=seed_int, default=0, help="the first seed (%(default)s)")
    p.add_argument(
        "--preset", default="lab", choices=sorted(PRESETS), help="learner parameters (%(default)s)"
    )


def _add_camera_profile_option(p: argparse.ArgumentParser, runs: str) -> None:
    """`--camera-profile`: the twin camera every `runs` of the study goes through."""
    p.add_argument(
        "--camera-profile", default="ideal", metavar="PROFILE",
        help=f"the twin camera of every {runs}: a bundled profile or a .yaml file (%(default)s)",
    )  # fmt: skip


def _add_execution_options(p: argparse.ArgumentParser, pieces: str) -> None:
    """Where a study runs and where it is kept."""
    p.add_argument(
        "--jobs", type=positive_int, default=1, help="worker processes, or Ray CPUs (%(default)s)"
    )
    p.add_argument("--ray", default=None, help="'local', 'auto' or a cluster address")
    p.add_argument("--retry-failed", action="store_true", help=f"rerun {pieces} that failed")
    p.add_argument(
        "--out", type=Path, required=True,
        help="the study's folder: a new one, or one of this study to resume",
    )  # fmt: skip


def _floats(values: list[str], option: str) -> tuple[float, ...]:
    try:
        return tuple(finite_float(v) for v in list_items(values))
    except argparse.ArgumentTypeError:
        raise ConfigError(option, f"{' '.join(values)!r}", allowed="finite numbers") from None


def _ints(values: list[str], option: str) -> tuple[int, ...]:
    try:
        return tuple(int(v) for v in list_items(values))
    except ValueError:
        raise ConfigError(option, f"{' '.join(values)!r}", allowed="whole numbers") from None


def _executor(args: argparse.Namespace) -> Any:
    from mazelab.study.camera import execute_camera
    from mazelab.study.executors import LocalPool, RayExecutor
    from mazelab.study.faults import execute_fault
    from mazelab.study.transfer import execute_transfer

    kinds: dict[str, Callable[[Any], dict[str, Any]]] = {
        "transfer": execute_transfer, "camera": execute_camera, "faults": execute_fault,
    }  # fmt: skip
    work = kinds.get(args.kind)
    if work is not None:
        if args.ray is None:
            return LocalPool(args.jobs, work)
        return RayExecutor(args.ray, args.jobs, work)
    return LocalPool(args.jobs) if args.ray is None else RayExecutor(args.ray, args.jobs)


def _bar() -> Any:
    state: dict[str, Progress] = {}

    def progress(done: int, running: int, failed: int, total: int) -> None:
        bar = state.setdefault("bar", Progress(total, "study"))
        bar.done = done
        bar.draw(f"{done} done, {running} running, {failed} failed")

    return progress, state


def _run_with_bar(
    run: Callable[..., dict[str, Any]], study: Any, args: argparse.Namespace, executor: Any
) -> dict[str, Any]:
    """A study's run with a progress bar; Ctrl-C says how many pieces are kept and that the
    same command goes on from them."""
    progress, state = _bar()
    try:
        summary = run(study, args.out, executor, progress, args.retry_failed)
    except KeyboardInterrupt:
        bar = state.get("bar")
        if bar is not None:
            bar.close()
        done = "none finished" if bar is None else f"{bar.done} of {bar.total} finished"
        raise KeyboardInterrupt(
            f"{done}, kept in {args.out}: the same command goes on from there"
        ) from None
    if "bar" in state:
        state["bar"].close()
    return summary


def run_and_report(
    run: Callable[..., dict[str, Any]],
    study: Any,
    args: argparse.Namespace,
    unit: str,
    files: str,
) -> int:
    """Run a study with a progress bar, then print its report and what it wrote."""
    summary = _run_with_bar(run, study, args, _executor(args))
    print((args.out / "report.md").read_text(encoding="utf-8"))
    print(
        f"{summary['runs']} {unit} ({summary['stopped']} stopped, {summary['failed']} failed); "
        f"wrote {args.out}/runs.csv, "
        f"{files}, report.md"
    )
    return 0


def _transfer(args: argparse.Namespace) -> int:
    from mazelab.study.transfer_study import TransferStudy, run_transfer

    with options_named((*STUDY_OPTIONS, "pretrain", "pretrain_trials"), {"moved": "--moved"}):
        study = TransferStudy(
            maze=args.maze, learners=parse_learners(args.learners),
            moved=_ints(args.moved, "--moved"), pretrain=args.pretrain,
            pretrain_trials=args.pretrain_trials, trials=args.trials, seeds=args.seeds,
            first_seed=args.first_seed, preset=args.preset, camera_profile=args.camera_profile,
        )  # fmt: skip
    return run_and_report(run_transfer, study, args, "runs", "summary.json, transfer.png")


def _camera(args: argparse.Namespace) -> int:
    from mazelab.study.camera_study import CameraStudy, run_camera

    with options_named((*STUDY_OPTIONS, "learner", "walk"), {"camera_profile": "--profiles"}):
        study = CameraStudy(
            maze=args.maze, profiles=tuple(list_items(args.profiles)), seeds=args.seeds,
            first_seed=args.first_seed, learner=args.learner, trials=args.trials,
            walk=args.walk, preset=args.preset,
        )  # fmt: skip
    return run_and_report(run_camera, study, args, "pieces", "summary.json")


def _surfaces(args: argparse.Namespace) -> int:
    from mazelab.study.executors import Executor, LocalPool, RayExecutor
    from mazelab.study.run_study import run_study

    fields = (*STUDY_OPTIONS, "surfaces", "roughness_scales", "noise_scale", "probe_readings")
    with options_named(fields):
        spec = _surfaces_spec(args)
    executor: Executor = (
        LocalPool(args.jobs) if args.ray is None else RayExecutor(args.ray, args.jobs)
    )
    summary = _run_with_bar(run_study, spec, args, executor)
    print((args.out / "report.md").read_text(encoding="utf-8"))
    print(
        f"{summary['runs']} runs ({summary['stopped']} stopped, {summary['failed']} failed, "
        f"{summary['resumed_finished']} done before); wrote {args.out}/runs.csv, "
        "summary.json, detection.png, learning.png, report.md"
    )
    return 0


def _surfaces_spec(args: argparse.Namespace) -> Any:
    """The surfaces study's plan from its options."""
    from mazelab.study.plan import StudySpec

    return StudySpec(
        maze=args.maze,
        surfaces=list_items(args.surfaces),
        roughness_scales=_floats(args.roughness_scales, "--roughness-scales"),
        learners=parse_learners(args.learners),
        seeds=args.seeds,
        first_seed=args.first_seed,
        trials=args.trials,
        preset=args.preset,
        noise_scale=args.noise_scale,
        probe_readings=args.probe_readings,
        camera_profile=args.camera_profile,
    )
