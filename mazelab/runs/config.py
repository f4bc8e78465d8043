"""Everything a run needs to be rerun: written to config.yaml, read back by --resume."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from learners.registry import learner_names
from mazelab.errors import ConfigError
from mazelab.link.client import RetryPolicy
from mazelab.runs.settings import LabSettings, TwinSettings
from mazelab.seeding import check_seed
from mazelab.simulation.presets import PRESETS
from mazelab.vision.camera import VIDEO_SUFFIXES

BACKENDS = ("twin", "real")
DETECTORS = ("disc", "blob", "paper")  # disc: the runs' default since 0.5.0

# config.yaml also records what answered HELLO; these keys are not settings
ROBOT_KEYS = ("firmware", "firmware_name", "protocol")
# ... and what a warm start carried over (`--init-from`)
NOTE_KEYS = (*ROBOT_KEYS, "warm_start")
TWIN_FIELDS = tuple(f.name for f in dataclasses.fields(TwinSettings))
LAB_FIELDS = tuple(f.name for f in dataclasses.fields(LabSettings))
GROUPS = {"twin": TwinSettings, "lab": LabSettings}


# the counts a config must keep in range: (field, least value, what is allowed)
COUNTS = (
    ("trials", 1, "a positive integer"),
    ("max_steps_per_trial", 1, ">= 1"),
    ("max_corrections", 0, ">= 0"),
    ("interventions", 0, ">= 0"),
    ("link_retries", 0, ">= 0"),
    ("checkpoint_every", 1, ">= 1"),
)


@dataclass(frozen=True)
class RunConfig:
    """A learning run on the twin or the real robot: what it learns, and the settings of the
    loop; `twin` and `lab` hold the settings only one backend uses.

    Args:
        maze: a bundled maze's name or a maze YAML file.
        learner: one of `learners.registry.learner_names()`.
        trials: trials to reach the goal (a given-up trial does not count).
        seed: seeds every random stream of the run (the learner's and the twin's).
        preset: the learner's parameters (`mazelab.simulation.presets`).
        overrides: learner parameters that replace the preset's (`epsilon_start`, `alpha`…).
        backend: `twin` or `real`.
        name: the run folder's name after its time (default `<maze>-<learner>`).
        baud: the radio link's rate (simulated on the twin).
        detector: `disc` (the runs'), `blob` or `paper`.
        record: a video file the camera's frames are written to.
        max_steps_per_trial: a trial not at the goal after this many steps (its given-up
            attempts included) stops the run.
        max_corrections: commands to bring the robot to a cell before a hand, or a stop.
        interventions: how often a lab assistant may lift the twin's robot back.
        link_retries: silent time-outs a command survives before the link is down.
        checkpoint_every: learning steps between checkpoints.
        fsync: make the step log durable before each command (the real robot's).
        init_from: a run folder, checkpoint or saved learner the learner starts from.
        twin: the twin's settings (`TwinSettings`).
        lab: the real robot's port and the lab's camera (`LabSettings`).
    """

    maze: str = "lab-15x15"
    learner: str = "q"
    trials: int = 25
    seed: int = 0
    preset: str = "lab"
    overrides: dict[str, Any] = field(default_factory=dict)
    backend: str = "twin"
    name: str = ""
    baud: int = 300  # the radio link's, simulated on the twin
    # loop
    detector: str = "disc"
    record: str | None = None
    max_steps_per_trial: int = 20_000
    max_corrections: int = 12
    interventions: int = 3
    link_retries: int = RetryPolicy.retries
    checkpoint_every: int = 50
    fsync: bool = True
    init_from: str | None = None
    twin: TwinSettings = field(default_factory=TwinSettings)
    lab: LabSettings = field(default_factory=LabSettings)

    def __post_init__(self) -> None:
        for name, group in GROUPS.items():
            if not isinstance(getattr(self, name), group):  # a dict, say: from_flat groups one
                raise ConfigError(
                    name, f"a {type(getattr(self, name)).__name__}", allowed=f"a {group.__name__}"
                )
        if self.learner not in learner_names():
            raise ConfigError(
                "learner", f"unknown learner {self.learner!r}", allowed=", ".join(learner_names())
            )
        if self.backend not in BACKENDS:
            raise ConfigError("backend", f"{self.backend!r}", allowed=", ".join(BACKENDS))
        if self.preset not in PRESETS:
            raise ConfigError(
                "preset", f"unknown preset {self.preset!r}", allowed=", ".join(PRESETS)
            )
        if self.detector not in DETECTORS:
            raise ConfigError("detector", f"{self.detector!r}", allowed=", ".join(DETECTORS))
        check_seed("seed", self.seed)
        if self.record is not None and Path(self.record).suffix.lower() not in VIDEO_SUFFIXES:
            raise ConfigError(
                "record", f"cannot write video {self.record}", allowed=", ".join(VIDEO_SUFFIXES)
            )
        if self.backend == "real" and not self.lab.port:
            raise ConfigError(
                "port", "missing for --backend real", allowed="a device such as /dev/ttyUSB0"
            )
        for name, least, allowed in COUNTS:
            if getattr(self, name) < least:
                raise ConfigError(name, f"{getattr(self, name)}", allowed=allowed)

    @classmethod
    def from_flat(cls, settings: Mapping[str, Any]) -> RunConfig:
        """A RunConfig from one flat mapping (command-line options, 0.10.0's config.yaml): the
        twin's and the lab's settings are picked out by name."""
        flat = dict(settings)
        twin = {k: flat.pop(k) for k in TWIN_FIELDS if k in flat}
        lab = {k: flat.pop(k) for k in LAB_FIELDS if k in flat}
        return cls(**flat, twin=TwinSettings(**twin), lab=LabSettings(**lab))

    def as_dict(self) -> dict[str, Any]:
        """Plain data for config.yaml."""
        return dataclasses.asdict(self)

    def write(self, path: Path, robot: Mapping[str, Any] | None = None) -> None:
        """config.yaml; `robot` (what answered HELLO: firmware, firmware_name, protocol; what a
        warm start carried over) is written beside the settings, for the record — `read` does
        not take it back."""
        data = self.as_dict()
        data.update({k: v for k, v in (robot or {}).items() if k in NOTE_KEYS})
        path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")

    @classmethod
    def read(cls, path: Path) -> RunConfig:
        """Read config.yaml (also 0.10.0's, with every setting at the top level); errors name
        the file and the field (`twin.drift` for one under `twin:`)."""
        try:
            data = yaml.safe_load(path.read_text(encoding="utf-8"))
        except (OSError, yaml.YAMLError) as exc:
            raise ConfigError("config", f"cannot read: {exc}", source=str(path)) from None
        if not isinstance(data, dict):
            raise ConfigError("top level", "expected a mapping", source=str(path))
        for key in NOTE_KEYS:
            data.pop(key, None)
        settings = {name: _read_group(name, group, data, path) for name, group in GROUPS.items()}
        _refuse_unknown(data, cls, path)
        try:
            return cls(**data, **settings)
        except ConfigError as exc:
            raise exc.located(str(path)) from None
        except TypeError as exc:
            raise ConfigError("config", str(exc), source=str(path)) from None


def _read_group(name: str, group: type, data: dict[str, Any], path: Path) -> Any:
    """The settings group `name` of config.yaml's `data` (its section, or in 0.10.0's layout
    its fields at the top level, which are taken out of `data`); errors name the field as
    the file has it."""
    section = data.pop(name, None) or {}
    if not isinstance(section, dict):
        raise ConfigError(name, "expected a mapping", source=str(path))
    _refuse_unknown(section, group, path, prefix=f"{name}.")
    flat = {k: data.pop(k) for k in list(data) if k in _field_names(group)}
    twice = sorted(set(section) & set(flat))
    if twice:
        raise ConfigError(
            twice[0], f"given twice, at the top level and under {name}:",
            allowed=f"{name}.{twice[0]} alone", source=str(path),
        )  # fmt: skip
    written = {k: f"{name}.{k}" for k in section} | {k: k for k in flat}
    try:
        return group(**section, **flat)
    except ConfigError as exc:
        field_name = written.get(exc.field, f"{name}.{exc.field}")
        raise ConfigError(field_name, exc.problem, allowed=exc.allowed, source=str(path)) from None
    except TypeError as exc:
        raise ConfigError(name, str(exc), source=str(path)) from None


def _field_names(group: type) -> set[str]:
    return {f.name for f in dataclasses.fields(group)}


def _refuse_unknown(data: Mapping[str, Any], group: type, path: Path, prefix: str = "") -> None:
    """A ConfigError naming the first key of `data` that is not a field of `group`."""
    known = _field_names(group)
    unknown = sorted(set(data) - known)
    if unknown:
        allowed = ", ".join(prefix + k for k in sorted(known))
        raise ConfigError(prefix + unknown[0], "unknown key", allowed=allowed, source=str(path))


def read_note(path: Path, key: str) -> Any:
    """A note written beside the settings in config.yaml (None if there is none)."""
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError):
        return None
    return data.get(key) if isinstance(data, dict) else None
