"""Backends by name: what the interface loop talks to. The only place where the core
reaches into `twin/` and `hardware/`, and only when asked (imports are lazy)."""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from functools import partial
from pathlib import Path
from typing import Any

from mazelab.directions import Cell, Direction
from mazelab.interface.lab_hand import Place
from mazelab.link.port import Link
from mazelab.maze.model import Maze
from mazelab.runs.config import RunConfig
from mazelab.runs.settings import TwinSettings
from mazelab.vision.camera import Camera, RecordingCamera
from mazelab.vision.camera_profile import load_camera_profile

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class TwinFigures:
    """What the twin's simulator has spent so far, and where its robot truly is."""

    physics_wall_s: float  # wall time in stepSimulation
    render_wall_s: float  # wall time rendering the camera's frames
    physics_steps: int
    true_cell: Cell | None  # None: the robot is off the grid


@dataclass
class Backend:
    """A link to a robot and a camera over its maze; `twin` is set for the twin (evaluation)."""

    name: str
    link: Link
    camera: Camera
    twin: Any = None
    snapshot: Callable[[Path], dict[str, Any]] | None = None  # the twin's exact state
    restore: Callable[[dict[str, Any], Path], None] | None = None
    # lift the robot onto a cell (the twin's hand, or the person at the terminal); False where
    # it cannot stand (a cube) or no one lifted it (`mazelab.interface.lab_hand.Place`)
    place: Place | None = None
    # the lab camera's grabs tried again so far (a dropped frame); the twin's never fail
    grab_retries: Callable[[], int] | None = None
    # the twin's own figures so far (`TwinFigures`); None on the real robot
    twin_figures: Callable[[], TwinFigures] | None = None

    def close(self) -> None:
        """Release camera, link and simulator."""
        self.camera.close()
        self.link.close()
        if self.twin is not None:
            self.twin.close()


class PacedLink:
    """Wraps the twin's link so that its virtual clock does not run ahead of the wall clock."""

    def __init__(self, inner: Any, speed: float = 1.0) -> None:
        self.inner = inner
        self.baud = inner.baud
        self.speed = speed
        self._virtual0 = inner.now_s()
        self._wall0 = time.monotonic()

    def write(self, data: bytes) -> None:
        """Send."""
        self.inner.write(data)

    def read(self, timeout_s: float, size: int = 1) -> bytes:
        """Read, then sleep until wall time has caught up with simulated time."""
        data: bytes = self.inner.read(timeout_s, size)
        ahead = (self.inner.now_s() - self._virtual0) / self.speed - (
            time.monotonic() - self._wall0
        )
        if ahead > 0:
            time.sleep(ahead)
        return data

    def now_s(self) -> float:
        """The virtual clock."""
        now: float = self.inner.now_s()
        return now

    def close(self) -> None:
        """Close the inner link."""
        self.inner.close()


def open_backend(config: RunConfig, maze: Maze) -> Backend:
    """The twin (in-process link, virtual clock) or the real robot (serial port, camera)."""
    if config.backend == "twin":
        from twin.camera_source import TwinCamera
        from twin.link_factory import twin_robot
        from twin.snapshot import restore, snapshot

        twin = config.twin
        robot = twin_robot(
            maze, _twin_config(config.seed, twin), baud=config.baud, faults=_link_faults(twin)
        )
        link: Link = PacedLink(robot.link) if twin.realtime else robot.link
        camera: Camera = TwinCamera(robot.world)
        backend = Backend(
            "twin",
            link,
            camera,
            twin=robot,
            snapshot=partial(snapshot, robot),
            restore=partial(restore, robot),
            place=partial(_lift, robot),
            twin_figures=partial(_figures, robot),
        )
    else:
        from hardware.camera import open_camera
        from hardware.serial_link import SerialLink

        assert config.lab.port is not None
        serial_link = SerialLink(config.lab.port, config.baud)
        try:
            lab_camera = open_camera(config.lab.camera)
        except Exception:
            serial_link.close()
            raise
        from mazelab.interface.person import PersonAtHand

        backend = Backend(
            "real",
            serial_link,
            lab_camera,
            place=PersonAtHand(can_stand=maze.is_free) if config.lab.ask_for_help else None,
            grab_retries=lambda: lab_camera.grab_retries,
        )
    if config.record:
        backend.camera = RecordingCamera(backend.camera, config.record)
    return backend


# -- the adapters' other parts, by name, for the CLI and the studies -------------------------
# Each imports its adapter only when called, so the core never loads pybullet or pyserial
# unless a command asks for the twin or the lab.


def _figures(robot: Any) -> TwinFigures:
    """The twin's figures so far, read from its world."""
    world = robot.world
    return TwinFigures(world.physics_wall_s, world.render_wall_s, world.steps, world.true_cell())


def _lift(robot: Any, cell: Cell, facing: Direction | None, why: str) -> bool:
    """The twin's lab hand: the robot lifted onto `cell`, facing the way its firmware believes
    (its own, whatever the host last heard: `facing` and `why` are for a person); False, and
    the robot left where it is, when the cell is a cube's (no one puts it there)."""
    if not robot.world.maze.is_free(cell):
        return False
    robot.world.place_robot(cell, robot.firmware.heading)
    return True


def serial_link(port: str, baud: int) -> Link:
    """The real robot's serial port (a device path or a pyserial URL)."""
    from hardware.serial_link import SerialLink

    return SerialLink(port, baud)


def lab_camera(spec: str) -> Camera:
    """The lab's camera: a device index, a URL, `snapshot:URL` or a video file."""
    from hardware.camera import open_camera

    return open_camera(spec)


def twin_world(maze: Maze, seed: int, camera_profile: str = "ideal") -> Any:
    """A twin scene with the robot at the start (the caller closes it)."""
    from twin.world import TwinConfig, TwinWorld

    return TwinWorld(maze, TwinConfig(seed=seed, camera=load_camera_profile(camera_profile)))


def twin_camera(world: Any) -> Camera:
    """The twin's overhead camera over `world`."""
    from twin.camera_source import TwinCamera

    return TwinCamera(world)


def _twin_config(seed: int, twin: TwinSettings) -> Any:
    """How the twin is built (`twin.world.TwinConfig`) from a run's or a server's settings."""
    from twin.world import TwinConfig

    return TwinConfig(
        seed=seed,
        noise_scale=twin.noise_scale,
        roughness_scale=twin.roughness_scale,
        surface=twin.surface,
        drift=twin.drift,
        line_miss=twin.line_miss,
        gui=twin.gui,
        camera=load_camera_profile(twin.camera_profile),
    )


def _link_faults(twin: TwinSettings) -> Any:
    """The radio's faults (`twin.sim_link.LinkFaults`) of the twin's settings."""
    from twin.sim_link import LinkFaults

    return LinkFaults(drop_byte=twin.byte_loss, reboot=twin.reboots)


def twin_pty_server(
    maze: Maze,
    seed: int,
    twin: TwinSettings,
    speed: float,
    baud: int,
    silent_after_s: float | None = None,
    frame_drop: float = 0.0,
    echo: bool = False,
    idle_noise: float = 0.0,
) -> Any:
    """A twin robot, built and faulted as `twin` says, behind a new pseudo-terminal
    (`.device`, `.serve()`, `.stop()`, `.counters`, `.silent`, `.render(ext)`); it stops
    answering for good once `silent_after_s` of its time have passed, host and robot hear
    their own bytes back with `echo`, a silent sender's receiver puts out a noise byte each
    byte time with chance `idle_noise`, and its camera drops each frame asked for with
    chance `frame_drop`."""
    from twin.pty_server import PtyServer

    faults = replace(_link_faults(twin), disconnect_at_s=silent_after_s)
    return PtyServer(
        maze, _twin_config(seed, twin), speed=speed, baud=baud, faults=faults,
        frame_drop=frame_drop, echo=echo, idle_noise=idle_noise,
    )  # fmt: skip


def camera_http_server(render: Callable[[str], bytes], port: int) -> Any:
    """Serve `render(".png")` at http://127.0.0.1:PORT/frame.png and an MJPEG stream of
    `render(".jpg")` at /stream.mjpg (`.start()`, `.url`, `.stream_url`, `.close()`)."""
    from twin.camera_server import CameraHttpServer

    return CameraHttpServer(render, port)


def ir_detection_curve(
    surface: str, roughness_scale: float, *, seed: int, readings: int, noise_scale: float
) -> Any:
    """The twin's front-IR detection curve for one surface (`.rates`, `.distances_in`,
    `.false_negative`, `.false_positive`), measured on a fresh probe twin."""
    from twin.ir_probe import detection_curve

    return detection_curve(
        surface,  # type: ignore[arg-type]
        roughness_scale,
        seed=seed,
        readings=readings,
        noise_scale=noise_scale,
    )
