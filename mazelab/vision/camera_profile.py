"""Camera profiles: how far a camera is from the ideal pinhole straight above the maze.

Each flaw is a parameter with its unit, off (0) by default; the twin renders them
(`twin.camera_flaws`), the vision has to live with them. Named profiles ship in
`assets/cameras/NAME.yaml`; a path to a YAML file of the same fields works too.
"""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from mazelab.errors import ConfigError
from mazelab.vision.types import CAMERA_HEIGHT_M

DEFAULT_PROFILE = "ideal"


@dataclass(frozen=True)
class CameraProfile:
    """A camera's flaws, each with its unit; `CameraProfile()` is the ideal camera."""

    name: str = DEFAULT_PROFILE
    width_px: int = 512
    height_px: int = 480
    field_margin: float = 0.04  # share of the floor's side seen beyond it on each side
    tilt_deg: float = 0.0  # optical axis from the vertical
    tilt_toward_deg: float = 0.0  # which way it leans: 0 north, 90 east (clockwise)
    roll_deg: float = 0.0  # rotation of the image about the optical axis (90: mounted turned)
    offset_east_m: float = 0.0  # the camera's position from above the maze centre
    offset_north_m: float = 0.0
    blur_px: float = 0.0  # defocus: Gaussian sigma in pixels
    gradient: float = 0.0  # lighting falling off left to right by this share
    vignetting: float = 0.0  # share of light lost at the image corners
    k1: float = 0.0  # radial distortion, OpenCV's convention (radius over focal length)
    k2: float = 0.0
    flicker: float = 0.0  # exposure varying frame to frame by up to ± this share
    noise_counts: float | None = None  # sensor noise sigma, gray levels (None: the robot's)
    jpeg_quality: int | None = None  # the driver's compression, 1..100 (None: none)
    supersample: int = 1  # render N× finer and average, as a sensor's pixel integrates
    mirrored: bool = False  # the driver mirrors the image left to right, as webcams may

    def __post_init__(self) -> None:
        checks: list[tuple[str, bool, str]] = [
            ("width_px", self.width_px >= 64, ">= 64 pixels"),
            ("height_px", self.height_px >= 64, ">= 64 pixels"),
            ("field_margin", 0.0 <= self.field_margin <= 1.0, "0..1"),
            ("tilt_deg", 0.0 <= self.tilt_deg <= 30.0, "0..30 degrees"),
            ("roll_deg", abs(self.roll_deg) <= 180.0, "-180..180 degrees"),
            ("blur_px", 0.0 <= self.blur_px <= 10.0, "0..10 pixels"),
            ("gradient", 0.0 <= self.gradient < 1.0, "0 <= gradient < 1"),
            ("vignetting", 0.0 <= self.vignetting < 1.0, "0 <= vignetting < 1"),
            ("k1", abs(self.k1) <= 1.0, "-1..1"),
            ("k2", abs(self.k2) <= 1.0, "-1..1"),
            ("flicker", 0.0 <= self.flicker < 1.0, "0 <= flicker < 1"),
            ("noise_counts", self.noise_counts is None or self.noise_counts >= 0, ">= 0"),
            ("supersample", 1 <= self.supersample <= 4, "1..4"),
            ("jpeg_quality", self.jpeg_quality is None or 1 <= self.jpeg_quality <= 100,
             "1..100 or null"),
            ("mirrored", isinstance(self.mirrored, bool), "true or false"),
        ]  # fmt: skip
        for field, ok, allowed in checks:
            if not ok:
                raise ConfigError(field, f"{getattr(self, field)!r}", allowed=allowed)

    @property
    def ideal_pose(self) -> bool:
        """Straight down from above the maze centre, north up."""
        return (self.tilt_deg, self.roll_deg, self.offset_east_m, self.offset_north_m) == (
            0.0, 0.0, 0.0, 0.0,
        )  # fmt: skip

    def as_dict(self) -> dict[str, Any]:
        """Plain data (for config.yaml and study files)."""
        return dataclasses.asdict(self)

    def aimed_at_centre(self) -> CameraProfile:
        """The same camera moved so that its tilted axis meets the floor at the maze centre
        (a camera on a boom to one side, pointed at the maze)."""
        reach = CAMERA_HEIGHT_M * math.tan(math.radians(self.tilt_deg))
        toward = math.radians(self.tilt_toward_deg)
        return dataclasses.replace(
            self, offset_east_m=-reach * math.sin(toward), offset_north_m=-reach * math.cos(toward)
        )


def camera_profile_names() -> list[str]:
    """The bundled profiles."""
    folder = resources.files("assets") / "cameras"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".yaml"))


def load_camera_profile(name_or_path: str | os.PathLike[str]) -> CameraProfile:
    """A bundled profile by name, or a YAML file of CameraProfile's fields."""
    text = str(name_or_path)
    bundled = resources.files("assets") / "cameras" / f"{text}.yaml"
    if bundled.is_file():
        source, raw = f"assets/cameras/{text}.yaml", bundled.read_text("utf-8")
    elif text.endswith((".yaml", ".yml")) and Path(text).is_file():
        source, raw = text, Path(text).read_text("utf-8")
    else:
        raise ConfigError(
            "camera_profile", f"no profile {text!r}",
            allowed=", ".join(camera_profile_names()) + ", or a .yaml file",
        )  # fmt: skip
    try:
        data = yaml.safe_load(raw)
        root = yaml.compose(raw, Loader=yaml.SafeLoader)
    except yaml.YAMLError as exc:
        raise ConfigError("camera_profile", f"not YAML ({exc})".replace("\n", " "),
                          source=source) from None  # fmt: skip
    if not isinstance(data, dict) or not isinstance(root, yaml.MappingNode):
        raise ConfigError("camera_profile", "not a mapping of fields", source=source)
    lines = {str(k.value): k.start_mark.line + 1 for k, _ in root.value}  # each key's line
    fields = {f.name: f.type for f in dataclasses.fields(CameraProfile)}
    for key, value in data.items():
        line = lines.get(str(key))
        if key not in fields:
            raise ConfigError(str(key), "unknown field", allowed=", ".join(fields),
                              source=source, line=line)  # fmt: skip
        if key == "mirrored" and not isinstance(value, bool):
            raise ConfigError(str(key), f"{value!r} is not true or false",
                              allowed="true or false", source=source, line=line)  # fmt: skip
        number = isinstance(value, int | float) and not isinstance(value, bool)
        if value is not None and not number and key not in ("name", "mirrored"):
            raise ConfigError(str(key), f"{value!r} is not a number", allowed="a number",
                              source=source, line=line)  # fmt: skip
    data.setdefault("name", Path(text).stem)
    try:
        return CameraProfile(**data)
    except ConfigError as exc:
        raise exc.located(source, lines.get(exc.field)) from None
