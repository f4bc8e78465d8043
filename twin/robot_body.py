"""The robot's body in PyBullet: URDF, two servo-driven wheels, its true pose."""

from __future__ import annotations

import math

import numpy as np

from twin._pybullet import BulletClient, p
from twin.params import ROBOT_URDF, RobotParams, asset_path

WHEELS = ("left_wheel_joint", "right_wheel_joint")
CASTERS = ("rear_caster", "front_caster")
BUMPER = "bumper"
BODY_FRICTION = 0.1


class RobotBody:
    """The URDF robot in one physics server; servos as velocity motors with a torque limit.

    `gains` are the two servos' speed gains (1 = nominal); their mismatch makes the robot
    veer, as two hand-modified hobby servos do.
    """

    def __init__(
        self, physics: BulletClient, params: RobotParams, x_m: float, y_m: float, yaw_rad: float
    ) -> None:
        self.physics = physics
        self.params = params
        self.body_id = int(
            self.physics.loadURDF(
                str(asset_path(ROBOT_URDF)),
                basePosition=[x_m, y_m, 0.0005],
                baseOrientation=p.getQuaternionFromEuler([0, 0, yaw_rad]),
            )
        )
        links = {}
        for j in range(self.physics.getNumJoints(self.body_id)):
            info = self.physics.getJointInfo(self.body_id, j)
            links[info[1].decode()] = j
            links[info[12].decode()] = j
        self.wheel_joints = [links[name] for name in WHEELS]
        self.bumper_link = links[BUMPER]
        for name in CASTERS:
            self.physics.changeDynamics(
                self.body_id, links[name], lateralFriction=0.0, rollingFriction=0.0,
                spinningFriction=0.0,
            )  # fmt: skip
        for joint in self.wheel_joints:
            self.physics.changeDynamics(self.body_id, joint, lateralFriction=params.wheel_friction)
        # smooth plastic body and bumper: scraping a cube or a border slides, it does not grip
        for link in (-1, self.bumper_link):
            self.physics.changeDynamics(self.body_id, link, lateralFriction=BODY_FRICTION)
        # PyBullet places and reports the base by its centre of mass, not the URDF frame.
        self.com_offset_m = tuple(self.physics.getDynamicsInfo(self.body_id, -1)[3])
        self.gains = np.ones(2)
        self._command = [0.0, 0.0]
        self._speed = [0.0, 0.0]  # the servos' actual speed commands, ramping to `_command`
        self._ramp_step = min(2.0, params.time_step_s / max(params.servo_ramp_s, 1e-9))
        self._apply()

    def set_commands(self, left: float, right: float) -> None:
        """Servo commands in [-1, 1] (1 = full speed forward); the servos ramp to them."""
        self._command = [max(-1.0, min(1.0, left)), max(-1.0, min(1.0, right))]

    def advance(self) -> None:
        """Ramp the servos' speeds one physics step toward their commands."""
        changed = False
        step = self._ramp_step
        for i in (0, 1):
            gap = self._command[i] - self._speed[i]
            if gap != 0.0:
                self._speed[i] = (
                    self._command[i]
                    if abs(gap) <= step
                    else self._speed[i] + (step if gap > 0 else -step)
                )
                changed = True
        if changed:
            self._apply()

    def servo_state(self) -> dict[str, list[float]]:
        """The servos' gains, commands and ramping speeds (JSON-ready)."""
        return {
            "gains": [float(g) for g in self.gains],
            "command": list(self._command),
            "speed": list(self._speed),
        }

    def load_servo_state(self, state: dict[str, list[float]]) -> None:
        """Inverse of `servo_state`; the motors are commanded accordingly."""
        self.gains = np.array(state["gains"], dtype=np.float64)
        self._command = [float(v) for v in state["command"]]
        self._speed = [float(v) for v in state["speed"]]
        self._apply()

    def _apply(self) -> None:
        omega = self.params.servo_speed_rad_per_s
        targets = [self._speed[0] * omega * self.gains[0], self._speed[1] * omega * self.gains[1]]
        torque = self.params.servo_torque_n_m
        self.physics.setJointMotorControlArray(
            self.body_id,
            self.wheel_joints,
            p.VELOCITY_CONTROL,
            targetVelocities=targets,
            forces=[torque, torque],
        )

    def pose(self) -> tuple[float, float, float]:
        """The true (x [m], y [m], yaw [rad]) — for the camera and the evaluation only."""
        (x, y, _), orn = self.physics.getBasePositionAndOrientation(self.body_id)
        yaw = math.atan2(
            2 * (orn[3] * orn[2] + orn[0] * orn[1]), 1 - 2 * (orn[1] * orn[1] + orn[2] * orn[2])
        )
        # PyBullet reports the centre of mass; the robot's centre (the disc, the axle) is
        # the URDF frame, offset from it
        ox, oy, _ = self.com_offset_m
        c, s = math.cos(yaw), math.sin(yaw)
        return x - (c * ox - s * oy), y - (s * ox + c * oy), yaw

    def bumper_reach_m(self) -> float:
        """How far the bumper's farthest point lies from the robot's centre (the URDF frame's
        origin, under the axle) [m], in three dimensions: rigid, so no tilt makes it reach
        farther across the floor."""
        physics, body = self.physics, self.body_id
        base_com, base_orn = physics.getBasePositionAndOrientation(body)
        base = np.reshape(physics.getMatrixFromQuaternion(base_orn), (3, 3))
        origin = np.asarray(base_com) - base @ np.asarray(self.com_offset_m)
        link_com, link_orn = physics.getLinkState(body, self.bumper_link, True)[:2]
        (shape,) = physics.getCollisionShapeData(body, self.bumper_link)
        dims, frame_pos, frame_orn = shape[3], shape[5], shape[6]
        box_pos, box_orn = p.multiplyTransforms(link_com, link_orn, frame_pos, frame_orn)
        box = np.reshape(physics.getMatrixFromQuaternion(box_orn), (3, 3))
        half = np.asarray(dims) / 2
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        corners = np.asarray(box_pos) + (signs * half) @ box.T
        return float(np.max(np.linalg.norm(corners - origin, axis=1)))

    def place(self, x_m: float, y_m: float, yaw_rad: float) -> None:
        """Put the robot at rest at a pose (a lab assistant lifting it)."""
        c, s = math.cos(yaw_rad), math.sin(yaw_rad)
        ox, oy, oz = self.com_offset_m
        self.physics.resetBasePositionAndOrientation(
            self.body_id,
            [x_m + c * ox - s * oy, y_m + s * ox + c * oy, 0.0005 + oz],
            p.getQuaternionFromEuler([0, 0, yaw_rad]),
        )
        self.physics.resetBaseVelocity(self.body_id, [0, 0, 0], [0, 0, 0])
        for joint in self.wheel_joints:
            self.physics.resetJointState(self.body_id, joint, 0.0, 0.0)
        self.stop_now()

    def stop_now(self) -> None:
        """Commands and servo speeds to zero at once (a reset, not a motion)."""
        self._command = [0.0, 0.0]
        self._speed = [0.0, 0.0]
        self._apply()
