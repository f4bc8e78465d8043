"""The fault study's work: a lab's faults by name, and one twin run with one of them — a
run that finishes, or one that stops (a robot the loop could not bring back, a link that went
down), which is an outcome to count, not a failure of the study."""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mazelab.errors import ConfigError
from mazelab.maze.graph import shortest_path_length
from mazelab.maze.io import load_maze
from mazelab.runs.config import RunConfig
from mazelab.runs.folder import write_json_atomic
from mazelab.runs.settings import TwinSettings
from mazelab.study.piece_log import piece_log
from mazelab.study.stopped import RunStopped, run_or_stop

log = logging.getLogger(__name__)
RESULT = "result.json"

# name: (default value, what it means); a value after "=" replaces the default
FAULTS: dict[str, tuple[str, str]] = {
    "none": ("", "no fault beyond the twin's calibrated noise"),
    "drift": ("0.03", "the servos' speed-gain difference (0.03 = 3%: the robot arcs)"),
    "line-miss": ("0.05", "the chance a tape crossing goes unseen"),
    "byte-loss": ("0.05", "the chance a byte on the radio is lost"),
    "rough": ("2", "rough cubes, every noise source times this"),
    "reboots": ("0.03", "the chance the robot power-cycles as a command reaches it idle"),
    "camera": ("webcam", "the twin camera's profile: its mounting and flaws"),
}
FAULTS_ALLOWED = (
    ", ".join(f"{n}[={v}]" if v else n for n, (v, _) in FAULTS.items()) + "; several joined by +"
)


@dataclass(frozen=True)
class Fault:
    """A lab's fault at one size, or several at once: (name, size) parts, each size as text
    (a number, or a camera profile)."""

    parts: tuple[tuple[str, str], ...] = (("none", ""),)

    @classmethod
    def named(cls, name: str) -> Fault:
        """The fault `name` at its default size."""
        return cls(((name, FAULTS[name][0]),))

    @property
    def label(self) -> str:
        """Its names and sizes: `none`, `drift-0.03`, `camera-webcam+drift-0.02`."""
        return "+".join(name if not size else f"{name}-{size}" for name, size in self.parts)

    def twin(self) -> TwinSettings:
        """The twin's settings with every part (a ConfigError naming --faults if a size is
        not allowed)."""
        fields: dict[str, Any] = {}
        for name, size in self.parts:
            fields |= _fields(name, size)
        try:
            return TwinSettings(**fields)
        except ConfigError as exc:  # the part whose size the twin refuses
            name = next(n for n, _ in self.parts if exc.field in _fields(n, "0"))
            size = dict(self.parts)[name]
            raise ConfigError(
                "--faults", f"{name}={size}", allowed=f"{name}: {exc.allowed}"
            ) from None


def _fields(name: str, size: str) -> dict[str, Any]:
    """The twin settings the fault `name` of `size` sets."""
    if name == "camera":
        return {"camera_profile": size}
    if name == "none":
        return {}
    try:
        number = float(size)
    except ValueError:
        raise ConfigError("--faults", f"{name}={size}", allowed=f"{name}: a number") from None
    by_name: dict[str, dict[str, Any]] = {
        "drift": {"drift": number},
        "line-miss": {"line_miss": number},
        "byte-loss": {"byte_loss": number},
        "rough": {"surface": "rough", "noise_scale": number},
        "reboots": {"reboots": number},
    }
    return by_name[name]


def parse_fault(text: str) -> Fault:
    """`name`, `name=size`, or several joined by `+` (`camera=webcam+drift=0.02`) as a
    Fault; a part without a size has its default one."""
    parts: list[tuple[str, str]] = []
    for part in text.split("+"):
        name, _, size = part.partition("=")
        name = name.strip()
        if name not in FAULTS:
            raise ConfigError("--faults", repr(text), allowed=FAULTS_ALLOWED)
        if name == "none" and (size or "+" in text):
            raise ConfigError("--faults", repr(text), allowed="none alone, without a size")
        if name in dict(parts):
            raise ConfigError("--faults", repr(text), allowed="each fault once in a combination")
        parts.append((name, size.strip() or FAULTS[name][0]))
    fault = Fault(tuple(parts))
    fault.twin()  # a size it does not take fails now, in one line
    return fault


@dataclass(frozen=True)
class FaultSpec:
    """One maze × learner × fault × seed of a fault study."""

    study_dir: str
    maze: str
    learner: str
    fault: Fault
    seed: int
    trials: int = 10
    preset: str = "lab"
    interventions: int = 3

    @property
    def key(self) -> str:
        """Its name, also its folder's."""
        maze = Path(self.maze).stem if self.maze.endswith((".yaml", ".yml")) else self.maze
        return f"{maze}-{self.learner}-{self.fault.label}-seed{self.seed}"

    @property
    def folder(self) -> Path:
        """Where its files go."""
        return Path(self.study_dir) / "runs" / self.key

    def config(self) -> RunConfig:
        """The twin run's settings."""
        return RunConfig(
            maze=self.maze, learner=self.learner, trials=self.trials, seed=self.seed,
            preset=self.preset, interventions=self.interventions, twin=self.fault.twin(),
        )  # fmt: skip


def execute_fault(spec: FaultSpec) -> dict[str, Any]:
    """Do `spec` (or finish it); returns its record: the run's outcome whether it finished or
    stopped, or the error of a piece that failed."""
    with piece_log(spec.folder):  # the run's warnings go to its folder, not the terminal
        return _execute_fault_piece(spec)


def _execute_fault_piece(spec: FaultSpec) -> dict[str, Any]:
    started = time.perf_counter()
    run = spec.folder / "run"
    shortest = shortest_path_length(load_maze(spec.maze))
    try:
        try:
            summary = run_or_stop(run, spec.config())
            result: dict[str, Any] = {
                "finished": True,
                "stop": None,
                "trials_done": summary["trials"],
                "total_actions": summary["total_actions"],
                "final_path": summary["final_path_length"],
                "on_shortest": summary["final_path_length"] == shortest,
                "corrections": summary["corrections"],
                "interventions": summary["interventions"],
                "aligns": summary["aligns"],
                "timeouts": summary["timeouts"],
                "link_retries": summary["link"]["retries"],
            }
        except RunStopped as stop:  # what the run did up to there is counted
            log.info("%s stopped: %s", spec.key, stop.reason)
            result = {"finished": False, "stop": stop.reason, **stop.so_far}
        record: dict[str, Any] = {"key": spec.key, "status": "ok", "result": result}
    except Exception as exc:  # a piece that broke is reported with its error, not lost
        log.warning("%s failed: %s", spec.key, exc)
        record = {"key": spec.key, "status": "failed", "error": f"{type(exc).__name__}: {exc}"}
    record.update(
        maze=spec.maze, learner=spec.learner, fault=spec.fault.label, seed=spec.seed,
        shortest_path=shortest, seconds=round(time.perf_counter() - started, 2),
    )  # fmt: skip
    write_json_atomic(spec.folder / RESULT, record)
    return record
