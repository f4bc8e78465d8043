"""The robot alone, in a render-only PyBullet client, for the camera's per-frame window.

TinyRenderer's cost grows with everything in the scene, not with the window drawn: a 44×44
window of the full maze took 3.4 ms, of the robot alone 0.7 ms. The static maze is rendered
once with its depth; each frame renders the robot here, posed as in the physics client, and
the camera keeps, pixel by pixel, whichever of the two is nearer (what one z-buffer over the
whole scene would keep: a cube's side still hides the robot's body behind it).
"""

from __future__ import annotations

import numpy as np

from twin._pybullet import BulletClient
from twin.params import ROBOT_URDF, asset_path


class RobotLayer:
    """A copy of one physics client's robot in a client of its own, for rendering only."""

    def __init__(self, source: BulletClient, source_body: int) -> None:
        self.source = source
        self.source_body = source_body
        self.physics = BulletClient()
        self.body = int(self.physics.loadURDF(str(asset_path(ROBOT_URDF))))
        self.joints = list(range(self.physics.getNumJoints(self.body)))

    def sync(self) -> None:
        """Pose the copy as the physics client's robot is now (base and joint angles)."""
        position, orientation = self.source.getBasePositionAndOrientation(self.source_body)
        self.physics.resetBasePositionAndOrientation(self.body, position, orientation)
        states = self.source.getJointStates(self.source_body, self.joints)
        for joint, state in zip(self.joints, states, strict=True):
            self.physics.resetJointState(self.body, joint, state[0])

    def close(self) -> None:
        """Disconnect the render client."""
        self.physics.close()


def nearer_of(
    gray: np.ndarray, depth: np.ndarray, under_gray: np.ndarray, under_depth: np.ndarray
) -> np.ndarray:
    """Per pixel, `gray` where its depth is nearer than `under_depth`, else `under_gray`."""
    out: np.ndarray = np.where(depth < under_depth, gray, under_gray)
    return out
