"""What a study runs: settings (surface, roughness scale) × learners × seeds, each an
independent run with its own folder."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from learners.registry import learner_names
from mazelab.errors import ConfigError
from mazelab.maze.io import load_maze, save_maze
from mazelab.maze.model import Maze, Obstacle
from mazelab.vision.camera_profile import load_camera_profile

SURFACE_SETTINGS = ("smooth", "rough", "mixed")


@dataclass(frozen=True)
class Setting:
    """An obstacle surface (`mixed`: rough and smooth cubes in a checkerboard) and the
    roughness scale of the rough ones."""

    surface: str
    roughness_scale: float = 1.0

    @property
    def key(self) -> str:
        """A short name, also the folder name."""
        if self.surface == "smooth" or self.roughness_scale == 1.0:
            return self.surface
        return f"{self.surface}-x{self.roughness_scale:g}"

    def maze(self, base: Maze) -> Maze:
        """`base` with this setting's surfaces."""
        if self.surface == "mixed":
            return base.replace_obstacles(
                Obstacle(o.cell, "rough" if sum(o.cell) % 2 else "smooth") for o in base.obstacles
            )
        return base.with_surfaces(self.surface)  # type: ignore[arg-type]


@dataclass(frozen=True)
class RunSpec:
    """One run of a study: everything a worker needs, plain data (picklable, JSON-able)."""

    study_dir: str
    maze: str  # the setting's maze file
    setting: str
    surface: str
    roughness_scale: float
    learner: str
    seed: int
    trials: int
    preset: str = "lab"
    noise_scale: float = 1.0
    probe_readings: int = 200
    camera_profile: str = "ideal"  # a bundled camera profile or a .yaml file of one

    @property
    def key(self) -> str:
        """Unique within the study; the run's folder name."""
        return f"{self.setting}-{self.learner}-s{self.seed}"

    @property
    def folder(self) -> Path:
        """Where the run keeps its files."""
        return Path(self.study_dir) / "runs" / self.key


@dataclass(frozen=True)
class StudySpec:
    """A surfaces study."""

    maze: str = "lab-6x6-6"
    surfaces: tuple[str, ...] = SURFACE_SETTINGS
    roughness_scales: tuple[float, ...] = (1.0,)
    learners: tuple[str, ...] = ("q",)
    seeds: int = 5
    first_seed: int = 0
    trials: int = 25
    preset: str = "lab"
    noise_scale: float = 1.0
    probe_readings: int = 200
    camera_profile: str = "ideal"  # the twin camera of every run: a bundled profile or a .yaml
    extra: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for surface in self.surfaces:
            if surface not in SURFACE_SETTINGS:
                raise ConfigError(
                    "--surfaces",
                    f"unknown surface {surface!r}",
                    allowed=", ".join(SURFACE_SETTINGS),
                )
        for name in self.learners:
            if name not in learner_names():
                raise ConfigError(
                    "--learners", f"unknown learner {name!r}", allowed=", ".join(learner_names())
                )
        if self.seeds < 1 or self.trials < 1:
            raise ConfigError("--seeds/--trials", f"{self.seeds}/{self.trials}", allowed=">= 1")
        if not all(0 <= scale < math.inf for scale in self.roughness_scales):  # nan fails too
            raise ConfigError(
                "--roughness-scales", f"{self.roughness_scales}", allowed="finite numbers >= 0"
            )
        if not 0 <= self.noise_scale < math.inf:
            raise ConfigError("--noise-scale", f"{self.noise_scale}", allowed=">= 0 (0: none)")
        load_camera_profile(self.camera_profile)  # an unknown one fails here, not in a worker
        load_maze(self.maze)  # and an unknown maze before the study's folder is made

    def settings(self) -> list[Setting]:
        """Every surface at every roughness scale (smooth needs none)."""
        out: list[Setting] = []
        for surface in self.surfaces:
            scales = (1.0,) if surface == "smooth" else self.roughness_scales
            out += [Setting(surface, float(scale)) for scale in scales]
        return out

    def as_dict(self) -> dict[str, Any]:
        """Plain data for study.json."""
        return without_ideal_camera(dataclasses.asdict(self))


def without_ideal_camera(study: dict[str, Any]) -> dict[str, Any]:
    """A study's options for study.json, without `camera_profile` when it is the ideal
    camera: studies from before 0.8.2 have none, and so resume as they were."""
    if study.get("camera_profile") == "ideal":
        return {k: v for k, v in study.items() if k != "camera_profile"}
    return study


def plan_runs(spec: StudySpec, study_dir: Path) -> list[RunSpec]:
    """Write each setting's maze into the study folder and list the runs, in a fixed order."""
    base = load_maze(spec.maze)
    mazes_dir = study_dir / "mazes"
    mazes_dir.mkdir(parents=True, exist_ok=True)
    runs = []
    for setting in spec.settings():
        path = mazes_dir / f"{setting.key}.yaml"
        save_maze(setting.maze(base), path, comment=f"{spec.maze}, surfaces: {setting.key}")
        for learner in spec.learners:
            for seed in range(spec.first_seed, spec.first_seed + spec.seeds):
                runs.append(
                    RunSpec(
                        study_dir=str(study_dir),
                        maze=str(path),
                        setting=setting.key,
                        surface=setting.surface,
                        roughness_scale=setting.roughness_scale,
                        learner=learner,
                        seed=seed,
                        trials=spec.trials,
                        preset=spec.preset,
                        noise_scale=spec.noise_scale,
                        probe_readings=spec.probe_readings,
                        camera_profile=spec.camera_profile,
                    )
                )
    return runs
