"""The robot's and the surfaces' physical constants, loaded from assets/ into SI units."""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from mazelab.errors import ConfigError
from mazelab.maze.model import INCH_M

ROBOT_URDF = "robot/robot.urdf"


def asset_path(relative: str) -> Path:
    """The file path of a bundled asset."""
    return Path(str(resources.files("assets") / relative))


@dataclass(frozen=True)
class IrParams:
    """IR proximity sensors [m, rad, ADC counts]."""

    mount_height_m: float
    mount_radius_m: float
    detection_range_m: float
    max_range_m: float
    cone_half_angle_rad: float
    rays: int
    beam_sigma_rad: float
    distance_offset_m: float
    ambient_counts: float
    threshold_counts: float
    additive_noise_counts: float


@dataclass(frozen=True)
class LineParams:
    """The three line-sensor pairs [m, ADC counts]."""

    forward_m: float
    spacing_m: float
    spot_radius_m: float
    black_counts: float
    white_counts: float
    threshold_counts: float
    noise_counts: float


@dataclass(frozen=True)
class FirmwareParams:
    """Calibration constants of the motion primitives [s, m, m/s, servo command 0..1]."""

    drive_command: float
    turn_command: float
    square_command: float
    creep_command: float
    approach_fast_m: float
    turn_time_per_quarter_s: float
    turn_time_half_s: float
    drive_speed_m_per_s: float
    line_to_centre_m: float
    debounce_ticks: int
    to_line_limit_s: float
    square_limit_s: float
    settle_ticks: int
    move_time_limit_s: float
    trim_per_square_tick: float
    trim_limit: float


@dataclass(frozen=True)
class RobotParams:
    """Everything in assets/robot/robot.yaml, in SI units."""

    body_radius_m: float
    height_m: float
    disc_radius_m: float
    mass_kg: float
    wheel_radius_m: float
    track_m: float
    servo_speed_rad_per_s: float
    servo_torque_n_m: float
    servo_ramp_s: float
    ir: IrParams
    line: LineParams
    touch_threshold_n: float
    time_step_s: float
    solver_iterations: int
    wheel_friction: float
    firmware: FirmwareParams
    servo_mismatch: float
    servo_jitter: float
    camera_noise_counts: float


@dataclass(frozen=True)
class SurfaceParams:
    """How one surface returns IR light (see assets/surfaces/surfaces.yaml)."""

    name: str
    reflectance: float
    exponent: float
    normal_sigma_rad: float
    dropout: float
    reading_sigma: float


def _get(data: dict[str, Any], path: str, source: str) -> float:
    node: Any = data
    for key in path.split("."):
        if not isinstance(node, dict) or key not in node:
            raise ConfigError(path, "missing", source=source)
        node = node[key]
    if not isinstance(node, int | float) or isinstance(node, bool):
        raise ConfigError(path, f"expected a number, got {node!r}", source=source)
    return float(node)


def _load_yaml(relative: str) -> tuple[dict[str, Any], str]:
    path = asset_path(relative)
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    if not isinstance(data, dict):
        raise ConfigError("top level", "expected a mapping", source=str(path))
    return data, str(path)


@functools.lru_cache(maxsize=1)
def load_robot_params() -> RobotParams:
    """The bundled robot parameters."""
    data, src = _load_yaml("robot/robot.yaml")

    def inch(path: str) -> float:
        return _get(data, path, src) * INCH_M

    def num(path: str) -> float:
        return _get(data, path, src)

    return RobotParams(
        body_radius_m=inch("body.diameter_in") / 2,
        height_m=inch("body.height_in"),
        disc_radius_m=inch("body.disc_diameter_in") / 2,
        mass_kg=num("body.mass_kg"),
        wheel_radius_m=inch("wheels.diameter_in") / 2,
        track_m=inch("wheels.track_in"),
        servo_speed_rad_per_s=num("servo.no_load_speed_rad_per_s"),
        servo_torque_n_m=num("servo.stall_torque_n_m"),
        servo_ramp_s=num("servo.ramp_s"),
        ir=IrParams(
            mount_height_m=inch("ir.mount_height_in"),
            mount_radius_m=inch("ir.mount_radius_in"),
            detection_range_m=inch("ir.detection_range_in"),
            max_range_m=inch("ir.max_range_in"),
            cone_half_angle_rad=math.radians(num("ir.cone_half_angle_deg")),
            rays=int(num("ir.rays")),
            beam_sigma_rad=math.radians(num("ir.beam_sigma_deg")),
            distance_offset_m=inch("ir.distance_offset_in"),
            ambient_counts=num("ir.ambient_counts"),
            threshold_counts=num("ir.threshold_counts"),
            additive_noise_counts=num("ir.additive_noise_counts"),
        ),
        line=LineParams(
            forward_m=inch("line.forward_in"),
            spacing_m=inch("line.spacing_in"),
            spot_radius_m=inch("line.spot_radius_in"),
            black_counts=num("line.black_counts"),
            white_counts=num("line.white_counts"),
            threshold_counts=num("line.threshold_counts"),
            noise_counts=num("line.noise_counts"),
        ),
        touch_threshold_n=num("touch.threshold_n"),
        time_step_s=num("physics.time_step_s"),
        solver_iterations=int(num("physics.solver_iterations")),
        wheel_friction=num("physics.wheel_friction"),
        firmware=FirmwareParams(
            drive_command=num("firmware.drive_command"),
            turn_command=num("firmware.turn_command"),
            square_command=num("firmware.square_command"),
            creep_command=num("firmware.creep_command"),
            approach_fast_m=inch("firmware.approach_fast_in"),
            turn_time_per_quarter_s=num("firmware.turn_time_per_quarter_s"),
            turn_time_half_s=num("firmware.turn_time_half_s"),
            drive_speed_m_per_s=inch("firmware.drive_speed_in_per_s"),
            line_to_centre_m=inch("firmware.line_to_centre_in"),
            debounce_ticks=int(num("firmware.debounce_ticks")),
            to_line_limit_s=num("firmware.to_line_limit_s"),
            square_limit_s=num("firmware.square_limit_s"),
            settle_ticks=int(num("firmware.settle_ticks")),
            move_time_limit_s=num("firmware.move_time_limit_s"),
            trim_per_square_tick=num("firmware.trim_per_square_tick"),
            trim_limit=num("firmware.trim_limit"),
        ),
        servo_mismatch=num("noise.servo_mismatch"),
        servo_jitter=num("noise.servo_jitter"),
        camera_noise_counts=num("noise.camera_counts"),
    )


@functools.lru_cache(maxsize=1)
def load_surfaces() -> dict[str, SurfaceParams]:
    """The bundled surface materials by name (smooth, rough, border)."""
    data, src = _load_yaml("surfaces/surfaces.yaml")
    surfaces = {}
    for name in data:
        surfaces[name] = SurfaceParams(
            name=name,
            reflectance=_get(data, f"{name}.reflectance", src),
            exponent=_get(data, f"{name}.exponent", src),
            normal_sigma_rad=math.radians(_get(data, f"{name}.normal_sigma_deg", src)),
            dropout=_get(data, f"{name}.dropout", src),
            reading_sigma=_get(data, f"{name}.reading_sigma", src),
        )
    for required in ("smooth", "rough", "border"):
        if required not in surfaces:
            raise ConfigError(required, "missing surface", source=src)
    return surfaces
