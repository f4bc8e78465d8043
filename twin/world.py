"""The twin's world: one PyBullet client with the maze, the robot, its sensors and camera."""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field

import numpy as np

from mazelab.directions import Cell, Direction
from mazelab.errors import ConfigError, DeviceError
from mazelab.maze.model import Maze, Surface
from mazelab.runs.settings import check_twin_physics
from mazelab.seeding import check_seed, make_rng
from mazelab.vision.camera_profile import CameraProfile
from twin._pybullet import BulletClient, p
from twin.camera import OverheadCamera
from twin.camera_flaws import CameraFlaws
from twin.clock import VirtualClock
from twin.noise import NoiseStream
from twin.params import RobotParams, load_robot_params, load_surfaces
from twin.ray_scene import RayScene
from twin.robot_body import RobotBody
from twin.robot_layer import RobotLayer
from twin.scene import Scene, build_scene
from twin.sensors.clearance import ObstacleClearance
from twin.sensors.ir import IrReading, IrSensors
from twin.sensors.line import LineReading, LineSensor
from twin.sensors.touch import TouchSensor

log = logging.getLogger(__name__)
SETTLE_STEPS = 20
# beyond the bumper's reach: Bullet keeps a contact point while the shapes are within 0.02 m,
# and the centre's estimate, which takes the robot as level, may be off by 0.01 m when tilted
CONTACT_SLACK_M = 0.03


@dataclass(frozen=True)
class TwinConfig:
    """How the twin is built: seed, noise, surfaces, drift, camera, display."""

    seed: int = 0
    noise_scale: float = 1.0
    roughness_scale: float = 1.0
    surface: Surface | None = None
    drift: float = 0.0
    line_miss: float = 0.0
    camera: CameraProfile = field(default_factory=CameraProfile)  # its mounting and flaws
    camera_fps: float = 30.0  # a frame is ready every 1/fps s; a grab waits for the next
    detection_cost_s: float = 0.0004  # the host's detection per frame, charged to the virtual
    # clock as a constant so that a seed still gives the same run bit for bit (0.4 ms: the
    # tracking detector when it was set; 0.8-1.3 ms with cold caches now: 1 s of 4,101 s)
    gui: bool = False

    def __post_init__(self) -> None:
        check_seed("seed", self.seed)
        check_twin_physics(
            self.noise_scale, self.roughness_scale, self.surface, self.drift, self.line_miss
        )
        if not self.camera_fps > 0:
            raise ConfigError("camera_fps", f"{self.camera_fps}", allowed="> 0 frames per second")
        if not self.detection_cost_s >= 0:
            raise ConfigError("detection_cost_s", f"{self.detection_cost_s}", allowed=">= 0 s")


class TwinWorld:
    """Physics, scene, robot body, sensors and camera of one twin, in its own physics server.

    Only the camera and the evaluation read the true pose; the firmware core's platform layer
    (`twin.core_firmware`) uses the servos, the sensors and the clock only.
    """

    def __init__(self, maze: Maze, config: TwinConfig | None = None) -> None:
        self.config = config or TwinConfig()
        self.maze = maze if self.config.surface is None else maze.with_surfaces(self.config.surface)
        self.params: RobotParams = load_robot_params()
        self.clock = VirtualClock()
        self.clock.configure(self.params.time_step_s)
        self.physics = self._connect(self.config.gui)
        self.physics.setGravity(0, 0, -9.81)
        self.physics.setPhysicsEngineParameter(
            fixedTimeStep=self.params.time_step_s,
            numSolverIterations=self.params.solver_iterations,
            deterministicOverlappingPairs=1,
        )
        self.scene: Scene = build_scene(self.physics, self.maze)
        self.ray_scene = RayScene(self.maze)  # where the IR casts its rays
        self._seed_streams(self.config.seed)
        self.camera = OverheadCamera(
            self.physics,
            self.scene.floor_side_m,
            profile=self.config.camera,
            noise=self.camera_noise,
            noise_counts=self._camera_noise_counts(),
        )
        self.camera.capture_background()
        self.camera_flaws = CameraFlaws(
            self.config.camera,
            self.camera.focal_px,
            (self.camera.width / 2, self.camera.height / 2 - 1.0),  # where the axis meets
            self.camera_flicker,
            outside_gray=self.camera.edge_gray(),
        )
        x, y = maze.cell_centre_m(maze.start)
        self.robot = RobotBody(self.physics, self.params, x, y, Direction.N.yaw_rad)
        if not self.config.gui:  # a window shows the physics client itself
            self.camera.attach_robot_layer(RobotLayer(self.physics, self.robot.body_id))
        reach_m = self.robot.bumper_reach_m() + CONTACT_SLACK_M
        self.touch = TouchSensor(
            self.physics, self.robot.body_id, self.robot.bumper_link, self.scene.floor_id,
            self.params.touch_threshold_n,
            ObstacleClearance(self.maze, reach_m) if reach_m < self.maze.cell_size_m else None,
        )  # fmt: skip
        self._build_sensors()
        for _ in range(SETTLE_STEPS):
            self.physics.stepSimulation()
        self._initial_state = self.physics.saveState()
        self.steps = 0
        self.physics_wall_s = 0.0
        self.render_wall_s = 0.0

    @property
    def client(self) -> int:
        """The physics server's id (for PyBullet calls made outside the twin)."""
        return self.physics.id

    @staticmethod
    def _connect(gui: bool) -> BulletClient:
        if not gui:
            return BulletClient()
        physics = BulletClient(p.GUI)
        if not physics.connected:
            raise DeviceError("--gui: PyBullet could not open a window (no display?); run headless")
        return physics

    def _seed_streams(self, seed: int) -> None:
        self.servo_rng = make_rng(seed, "twin/servo")
        self.ir_noise = NoiseStream(make_rng(seed, "twin/ir"))
        self.line_noise = NoiseStream(make_rng(seed, "twin/line"))
        self.line_miss_draws = NoiseStream(make_rng(seed, "twin/line-miss"))
        self.camera_noise = NoiseStream(make_rng(seed, "twin/camera"))
        self.camera_flicker = NoiseStream(make_rng(seed, "twin/camera-flicker"))
        scale = self.config.noise_scale * self.params.servo_mismatch
        mismatch = self.servo_rng.normal(0.0, 1.0, 2) * scale
        drift = self.config.drift / 2
        self.base_gains = np.array([1 + mismatch[0] + drift, 1 + mismatch[1] - drift])

    def _camera_noise_counts(self) -> float:
        """Sensor noise sigma [gray levels]: the profile's, else the robot's lens noise."""
        counts = self.config.camera.noise_counts
        base = self.params.camera_noise_counts if counts is None else counts
        return base * self.config.noise_scale

    def _build_sensors(self) -> None:
        self.ir = IrSensors(
            self.ray_scene.physics,
            self.params.ir,
            load_surfaces(),
            self.ray_scene.scene.surface_of_body,
            self.ir_noise,
            self.config.noise_scale,
            self.config.roughness_scale,
        )
        assert self.scene.pattern is not None
        self.line = LineSensor(
            self.params.line,
            self.scene.pattern,
            self.line_noise,
            self.config.noise_scale,
            self.config.line_miss,
            self.line_miss_draws,
        )
        self.robot.gains = self.base_gains.copy()

    def reset(self, seed: int | None = None) -> None:
        """Back to the state right after construction (robot at rest on the start cell)."""
        self.physics.restoreState(self._initial_state)
        self._seed_streams(self.config.seed if seed is None else seed)
        self.camera.use_noise(self.camera_noise)
        self.camera_flaws.use_flicker(self.camera_flicker)
        self._build_sensors()
        self.robot.stop_now()
        self.clock = VirtualClock()
        self.clock.configure(self.params.time_step_s)
        self.steps = 0

    # -- physics -----------------------------------------------------------------------
    def step(self) -> None:
        """One physics step (one firmware control period) on the virtual clock."""
        started = time.perf_counter()
        self.robot.advance()
        self.physics.stepSimulation()
        self.clock.tick()
        self.steps += 1
        self.physics_wall_s += time.perf_counter() - started

    def jitter_servos(self) -> None:
        """New per-primitive servo speed gains (supply and load vary between motions)."""
        scale = self.config.noise_scale * self.params.servo_jitter
        if scale > 0:
            self.robot.gains = self.base_gains * (1 + self.servo_rng.normal(0.0, scale, 2))

    # -- sensing (physics of the sensors; what the firmware core is given) --------------
    def read_ir(self) -> IrReading:
        """The four IR sensors at the robot's current pose."""
        return self.ir.read(*self.robot.pose())

    def read_line(self) -> LineReading:
        """The three line-sensor pairs at the robot's current pose."""
        return self.line.read(*self.robot.pose())

    def read_line_counts(self) -> tuple[int, int, int]:
        """The three line-sensor pairs' ADC counts at the robot's current pose."""
        return self.line.counts(*self.robot.pose())

    def read_touch(self) -> bool:
        """The bumper switch (its contacts asked for: a pose would cost as much)."""
        return self.touch.read()

    def read_line_and_touch(self) -> tuple[tuple[int, int, int], bool]:
        """What a drive reads every control tick: the line counts and the bumper switch, from
        one look at the robot's pose."""
        x, y, yaw = self.robot.pose()
        return self.line.counts(x, y, yaw), self.touch.read((x, y))

    # -- the evaluation's view -----------------------------------------------------------
    def true_pose(self) -> tuple[float, float, float]:
        """The robot's true (x [m], y [m], yaw [rad])."""
        return self.robot.pose()

    def true_cell(self) -> Cell | None:
        """The cell under the robot's centre, or None if it is off the grid."""
        x, y, _ = self.robot.pose()
        return self.maze.cell_at_m(x, y)

    def camera_frame(self) -> np.ndarray:
        """One overhead frame (uint8, height × width) with the camera's flaws and noise."""
        started = time.perf_counter()
        x, y, _ = self.robot.pose()
        window = self.camera.robot_window(
            x, y, self.params.body_radius_m + 0.006, self.params.height_m
        )
        clean = self.camera_flaws.optics(self.camera.clean_frame(window))
        frame = self.camera_flaws.compress(self.camera.add_noise(clean))
        self.render_wall_s += time.perf_counter() - started
        return frame

    def place_robot(
        self,
        cell: Cell,
        heading: Direction = Direction.N,
        offset_m: tuple[float, float] = (0.0, 0.0),
        yaw_error_rad: float = 0.0,
    ) -> None:
        """Lift the robot onto a cell (tests, lab set-up); then let it settle."""
        x, y = self.maze.cell_centre_m(cell)
        self.robot.place(x + offset_m[0], y + offset_m[1], heading.yaw_rad + yaw_error_rad)
        for _ in range(5):
            self.step()

    def close(self) -> None:
        """Disconnect the clients."""
        if self.camera.robot_layer is not None:
            self.camera.robot_layer.close()
        self.ray_scene.close()
        self.physics.close()
