"""`mazelab run`: the learning loop on the twin (default) or the real robot."""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path
from typing import Any

from learners.registry import LEARNERS, learner_names
from mazelab.cli.lists import (
    add_baud_option,
    add_camera_profile_option,
    add_maze_option,
    add_noise_scale_option,
    add_twin_fault_options,
    check_backend_options,
    options_named,
    positive_int,
    seed_int,
)
from mazelab.cli.loop_options import add_loop_options
from mazelab.cli.run_text import summary_text
from mazelab.cli.simulate import (
    OVERRIDES,
    add_override_options,
    check_overrides_apply,
    collect_overrides,
)
from mazelab.cli.view import LiveView, NoView, add_view_options
from mazelab.errors import ConfigError, MazelabError
from mazelab.interface.state import LoopState
from mazelab.progress import Progress
from mazelab.runs.config import BACKENDS, DETECTORS, LAB_FIELDS, TWIN_FIELDS, RunConfig
from mazelab.runs.folder import CHECKPOINT, fresh_folder
from mazelab.simulation.presets import PRESETS


def register(sub: Any) -> None:
    """Add `run`."""
    p = sub.add_parser("run", help="learn the maze on the twin or the real robot")
    add_maze_option(p, "lab-15x15")
    p.add_argument(
        "--learner", default="q", help=f"one of {', '.join(learner_names())} (%(default)s)"
    )
    p.add_argument("--trials", type=positive_int, default=25, help="trials (%(default)s)")
    p.add_argument(
        "--seed", type=seed_int, default=0, help="seed of every random stream (%(default)s)"
    )
    p.add_argument(
        "--preset", default="lab", choices=sorted(PRESETS), help="learner parameters (%(default)s)"
    )
    p.add_argument("--backend", default="twin", choices=BACKENDS, help="(%(default)s)")
    p.add_argument(
        "--out", type=Path, default=None, help="run folder (default runs/<time>-<maze>-<learner>)"
    )
    p.add_argument("--resume", type=Path, default=None, metavar="DIR", help="continue a run folder")
    p.add_argument("--realtime", action="store_true", help="twin: pace to wall time")
    p.add_argument("--gui", action="store_true", help="twin: PyBullet's window (needs a display)")
    p.add_argument("--port", help="real: serial port or pyserial URL")
    p.add_argument(
        "--ask-for-help", action="store_true",
        help="real: when the robot cannot be set right, ask the person at this terminal to "
        "(up to --interventions times) instead of stopping",
    )  # fmt: skip
    add_baud_option(p)
    p.add_argument(
        "--camera", default=None,  # None: not given (a resume keeps config.yaml's)
        help="real: device index, stream URL, snapshot:URL, video or image file (0)",
    )  # fmt: skip
    p.add_argument(
        "--detector", default="disc", choices=DETECTORS,
        help="disc: local contrast, trusted detections only (%(default)s); blob: the earlier "
        "global threshold; paper: the paper's six-pixel scan",
    )  # fmt: skip
    add_camera_profile_option(p)
    p.add_argument("--record", help="record the camera to FILE.mp4")
    add_noise_scale_option(p)
    add_twin_fault_options(p)
    add_loop_options(p)
    p.add_argument(
        "--init-from", metavar="SOURCE",
        help="start the learner from a run folder, a checkpoint.json or a saved learner "
        "(mazelab simulate --save-learners); ε continues unless --epsilon-* is given",
    )  # fmt: skip
    p.add_argument("--no-fsync", action="store_true", help="do not fsync the step log")
    add_view_options(p)
    add_override_options(p)
    p.set_defaults(handler=_run, default_of=p.get_default)


# a refused setting with one of these names came from the option of that name
RUN_OPTIONS = frozenset(
    {f.name for f in dataclasses.fields(RunConfig)} - {"twin", "lab"} | {*TWIN_FIELDS, *LAB_FIELDS}
)


def progress_note(state: LoopState, trials: int) -> str:
    """The progress line's note: the trial just finished (the line a log gets per trial), or
    the one running."""
    if state.steps_in_trial == 0 and state.actions_per_trial:
        return (
            f"trial {len(state.actions_per_trial)} took {state.actions_per_trial[-1]} actions, "
            f"{state.total_actions} in all"
        )
    return (
        f"trial {min(state.trial + 1, trials)}, {state.steps_in_trial} actions so far, "
        f"{state.total_actions} in all"
    )


def _run(args: argparse.Namespace) -> int:

    bar: Progress | None = None

    def progress(state: LoopState, trials: int) -> None:
        nonlocal bar
        if bar is None:
            bar = Progress(trials, "run")
        bar.done = state.trial
        bar.draw(progress_note(state, trials))

    from mazelab.runs.launch import resume_run, start_run  # the run's modules: only for a run

    if args.resume is not None:
        _check_alone_with_resume(args)
    config = None if args.resume is not None else _config_from_args(args)
    if config is None:
        folder = args.resume
    else:
        folder = fresh_folder(
            args.out, Path("runs"), config.name or f"{config.maze}-{config.learner}"
        )
    view = LiveView(args, folder) if args.view else NoView()
    try:
        view.running()
        if config is None:
            summary = resume_run(folder, progress, view.feed, **_relocation(args))
        else:
            with options_named(RUN_OPTIONS):
                folder, summary = start_run(config, folder, progress, view.feed)
    except BaseException as exc:
        # a new run's folder stays only once the run began; a resumed one's is always there
        began = bar is not None or (args.resume is None and folder.exists())
        stopped = _stopped(exc, folder, began, bar, view)
        if stopped is exc:
            raise
        raise stopped from None
    view.close("finished")
    if bar is not None:
        bar.close()
    print(summary_text(summary))
    print(f"run folder: {folder} (summary.json, steps.jsonl, actions.png, path.png, timing.png)")
    return 0


def _stopped(
    exc: BaseException, folder: Path, began: bool, bar: Progress | None, view: Any
) -> BaseException:
    """What to raise for a run stopped by `exc`: Ctrl-C, and a robot, camera or link that
    gave out once the run `began`, say which folder `--resume` continues (from its
    checkpoint, or from the start when the run stopped before its first one); anything else
    is raised as it is."""
    if bar is not None:
        bar.close()
    reason = " ".join(str(exc).split()) or type(exc).__name__
    hint = _resume_hint(folder)
    if isinstance(exc, KeyboardInterrupt):
        view.close("stopped", f"interrupted; {hint or 'nothing was kept'}")
        return KeyboardInterrupt(hint or "before the run began: nothing was kept")
    view.close("stopped", reason)
    if isinstance(exc, MazelabError) and began and hint:  # it ran, and can go on
        return MazelabError(f"{reason}; {hint}")
    return exc


def _resume_hint(folder: Path) -> str | None:
    """How to go on with a stopped run's folder; None if it left none."""
    if (folder / CHECKPOINT).exists():
        return f"the run is kept: mazelab run --resume {folder}"
    if folder.exists():
        return (
            f"the run is kept, before its first checkpoint: mazelab run --resume {folder} "
            "starts it over"
        )
    return None


# what may come with --resume: how to watch the run (its settings are in its config.yaml),
# and what is not run's own (the command's global options, the dispatch)
WITH_RESUME = frozenset(
    {"resume", "view", "view_port", "view_host", "handler", "default_of", "command", "debug"}
    | {"verbose", "port", "camera"}  # a lab run's robot and camera where they are now
    | {"ask_for_help"}  # and the person at the terminal as its hand from now on
)


def _relocation(args: argparse.Namespace) -> dict[str, Any]:
    """`--port` and `--camera` given with --resume (None: as config.yaml has them), and
    `--ask-for-help`."""
    given: dict[str, Any] = {
        name: getattr(args, name) if getattr(args, name) != args.default_of(name) else None
        for name in ("port", "camera")
    }
    return {**given, "ask_for_help": args.ask_for_help}


def _check_alone_with_resume(args: argparse.Namespace) -> None:
    """A ConfigError naming the first option given with --resume that a resume would ignore
    (a resumed run keeps the settings it was started with)."""
    for dest, value in vars(args).items():
        if dest not in WITH_RESUME and value != args.default_of(dest):
            raise ConfigError(
                "--" + dest.replace("_", "-"),
                "given with --resume, where the run keeps the settings of its config.yaml",
                allowed="--resume FOLDER alone, or with --view, --view-port, --view-host, and "
                "for a lab run --port, --camera and --ask-for-help",
            )


# the options one backend uses and the other does not ("twin:" and "real:" in --help)
TWIN_ONLY = (
    *("realtime", "gui", "camera_profile", "noise_scale", "roughness_scale", "surface"),
    *("drift", "line_miss", "byte_loss", "reboots"),
)
REAL_ONLY = ("port", "camera", "ask_for_help")


def _config_from_args(args: argparse.Namespace) -> RunConfig:
    """The options that are RunConfig fields, by name, plus learner overrides and fsync."""
    check_backend_options(args, args.default_of, TWIN_ONLY, REAL_ONLY)
    given = args.interventions != args.default_of("interventions")
    if args.backend == "real" and given and not args.ask_for_help:
        raise ConfigError(
            "--interventions", "given for the real robot without --ask-for-help",
            allowed="--ask-for-help too (the person at the terminal is the hand), or neither",
        )  # fmt: skip
    values = {k: v for k, v in vars(args).items() if k in RUN_OPTIONS - set(OVERRIDES)}
    if values.get("camera") is None:
        values.pop("camera", None)  # the lab's default camera, device 0
    values["max_steps_per_trial"] = args.trial_step_cap  # the learner's has the field's name
    overrides = collect_overrides(args)
    if args.learner in LEARNERS:  # (an unknown one is refused by RunConfig, with the choices)
        check_overrides_apply((args.learner,), overrides)
    with options_named(RUN_OPTIONS):
        return RunConfig.from_flat({**values, "overrides": overrides, "fsync": not args.no_fsync})
