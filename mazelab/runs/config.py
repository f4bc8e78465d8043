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
from mazelab.maze.model import SURFACES
from mazelab.seeding import check_seed
from mazelab.simulation.presets import PRESETS
from mazelab.vision.camera import VIDEO_SUFFIXES
from mazelab.vision.camera_profile import load_camera_profile

BACKENDS = ("twin", "real")
DETECTORS = ("disc", "blob", "paper")  # disc: the runs' default since 0.5.0

# config.yaml also records what answered HELLO; these keys are not settings
ROBOT_KEYS = ("firmware", "firmware_name", "protocol")
# ... and what a warm start carried over (`--init-from`)
NOTE_KEYS = (*ROBOT_KEYS, "warm_start")


@dataclass(frozen=True)
class RunConfig:
    """A learning run on the twin or the real robot."""

    maze: str = "lab-15x15"
    learner: str = "q"
    trials: int = 25
    seed: int = 0
    preset: str = "lab"
    overrides: dict[str, Any] = field(default_factory=dict)
    backend: str = "twin"
    name: str = ""
    # twin
    noise_scale: float = 1.0
    roughness_scale: float = 1.0
    surface: str | None = None
    drift: float = 0.0
    line_miss: float = 0.0
    byte_loss: float = 0.0
    realtime: bool = False
    gui: bool = False
    camera_profile: str = "ideal"  # a bundled camera profile or a .yaml file of one
    # real robot
    port: str | None = None
    baud: int = 300
    camera: str = "0"
    # loop
    detector: str = "disc"
    record: str | None = None
    max_steps_per_trial: int = 20_000
    max_corrections: int = 12
    interventions: int = 3
    checkpoint_every: int = 50
    fsync: bool = True
    init_from: str | None = None  # a run folder, checkpoint or saved learner to start from

    def __post_init__(self) -> None:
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
        load_camera_profile(self.camera_profile)  # an unknown profile fails here, in one line
        if self.surface is not None and self.surface not in SURFACES:
            raise ConfigError("surface", f"{self.surface!r}", allowed=", ".join(SURFACES))
        if self.trials < 1:
            raise ConfigError("trials", f"{self.trials}", allowed="a positive integer")
        check_seed("seed", self.seed)
        if self.record is not None and Path(self.record).suffix.lower() not in VIDEO_SUFFIXES:
            raise ConfigError(
                "record", f"cannot write video {self.record}", allowed=", ".join(VIDEO_SUFFIXES)
            )
        if self.backend == "real" and not self.port:
            raise ConfigError(
                "port", "missing for --backend real", allowed="a device such as /dev/ttyUSB0"
            )
        if not 0.0 <= self.byte_loss <= 1.0:
            raise ConfigError("byte_loss", f"{self.byte_loss}", allowed="a probability 0..1")
        if self.interventions < 0:
            raise ConfigError("interventions", f"{self.interventions}", allowed=">= 0")
        if self.checkpoint_every < 1:
            raise ConfigError("checkpoint_every", f"{self.checkpoint_every}", allowed=">= 1")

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
        """Read config.yaml; errors name the file and the field."""
        try:
            data = yaml.safe_load(path.read_text(encoding="utf-8"))
        except (OSError, yaml.YAMLError) as exc:
            raise ConfigError("config", f"cannot read: {exc}", source=str(path)) from None
        if not isinstance(data, dict):
            raise ConfigError("top level", "expected a mapping", source=str(path))
        for key in NOTE_KEYS:
            data.pop(key, None)
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise ConfigError(
                unknown[0], "unknown key", allowed=", ".join(sorted(known)), source=str(path)
            )
        try:
            return cls(**data)
        except ConfigError as exc:
            raise exc.located(str(path)) from None
        except TypeError as exc:
            raise ConfigError("config", str(exc), source=str(path)) from None


def read_note(path: Path, key: str) -> Any:
    """A note written beside the settings in config.yaml (None if there is none)."""
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError):
        return None
    return data.get(key) if isinstance(data, dict) else None
