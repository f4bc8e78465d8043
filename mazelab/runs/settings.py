"""The groups of a run's settings that belong to one backend: the twin's (`twin:` in
config.yaml) and the lab's (`lab:`), each validated once, here. `check_twin_physics` is the
one check of the twin's physical settings: `twin.world.TwinConfig` calls it too."""

from __future__ import annotations

from dataclasses import dataclass

from mazelab.errors import ConfigError
from mazelab.maze.model import SURFACES, Surface
from mazelab.vision.camera_profile import load_camera_profile


def check_twin_physics(
    noise_scale: float, roughness_scale: float, surface: str | None, drift: float, line_miss: float
) -> None:
    """A ConfigError naming the first physical twin setting out of its range."""
    if not noise_scale >= 0:  # written so that nan fails too
        raise ConfigError("noise_scale", f"{noise_scale}", allowed=">= 0 (0 turns noise off)")
    if not roughness_scale >= 0:
        raise ConfigError("roughness_scale", f"{roughness_scale}", allowed=">= 0")
    if surface is not None and surface not in SURFACES:
        raise ConfigError("surface", f"{surface!r}", allowed=", ".join(SURFACES))
    if not -0.5 < drift < 0.5:
        raise ConfigError("drift", f"{drift}", allowed="-0.5 < drift < 0.5 (servo gain difference)")
    if not 0.0 <= line_miss <= 1.0:
        raise ConfigError(
            "line_miss", f"{line_miss}", allowed="a probability 0..1 per tape crossing"
        )


@dataclass(frozen=True)
class TwinSettings:
    """How a run builds the twin: its noise, surfaces, faults, camera and display.

    Args:
        noise_scale: scales every sensor and servo noise (0 turns them off).
        roughness_scale: scales how much a rough obstacle surface scatters the IR.
        surface: gives every obstacle this surface (`smooth` or `rough`), else the maze's.
        drift: the servos' speed-gain difference (0.01 = 1%: the robot arcs).
        line_miss: the chance a tape crossing goes unseen (the robot loses count of cells).
        byte_loss: the chance a byte on the simulated radio link is lost.
        reboots: the chance the robot power-cycles, idle, as a command reaches it (a glitch).
        camera_profile: a bundled camera profile (`ideal`, `webcam`, `poor`) or a .yaml file.
        realtime: pace the twin to wall time.
        gui: show PyBullet's window instead of running headless.
    """

    noise_scale: float = 1.0
    roughness_scale: float = 1.0
    surface: Surface | None = None
    drift: float = 0.0
    line_miss: float = 0.0
    byte_loss: float = 0.0
    reboots: float = 0.0
    camera_profile: str = "ideal"
    realtime: bool = False
    gui: bool = False

    def __post_init__(self) -> None:
        check_twin_physics(
            self.noise_scale, self.roughness_scale, self.surface, self.drift, self.line_miss
        )
        for name in ("byte_loss", "reboots"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise ConfigError(name, f"{value}", allowed="a probability 0..1")
        load_camera_profile(self.camera_profile)  # an unknown profile fails here, in one line


@dataclass(frozen=True)
class LabSettings:
    """Where a run finds the real robot and the lab's camera.

    Args:
        port: the robot's serial port: a device (/dev/ttyUSB0) or a pyserial URL.
        camera: the overhead camera: a device index, a URL, `snapshot:URL` or a video file.
        ask_for_help: when the loop cannot set the robot right, ask the person at the
            terminal to (up to `RunConfig.interventions` times a run) instead of stopping.
    """

    port: str | None = None
    camera: str = "0"
    ask_for_help: bool = False
