"""The robot alone, in a render-only PyBullet client, for the camera's per-frame window.

TinyRenderer's cost grows with everything in the scene, not with the window drawn: a 44×44
window of the full maze took 3.4 ms, of the robot alone 0.7 ms. The static maze is rendered
once with its depth; each frame renders the robot here, posed as in the physics client, and
the camera keeps, pixel by pixel, whichever of the two is nearer (what one z-buffer over the
whole scene would keep: a cube's side still hides the robot's body behind it).
"""

from __future__ import annotations

import numpy as np

from twin._pybullet import p
from twin.params import ROBOT_URDF, asset_path


class RobotLayer:
    """A copy of one physics client's robot in a client of its own, for rendering only."""

    def __init__(self, source_client: int, source_body: int) -> None:
        self.source_client = source_client
        self.source_body = source_body
        self.client = int(p.connect(p.DIRECT))
        self.body = int(p.loadURDF(str(asset_path(ROBOT_URDF)), physicsClientId=self.client))
        self.joints = list(range(p.getNumJoints(self.body, physicsClientId=self.client)))

    def sync(self) -> None:
        """Pose the copy as the physics client's robot is now (base and joint angles)."""
        position, orientation = p.getBasePositionAndOrientation(
            self.source_body, physicsClientId=self.source_client
        )
        p.resetBasePositionAndOrientation(
            self.body, position, orientation, physicsClientId=self.client
        )
        states = p.getJointStates(self.source_body, self.joints, physicsClientId=self.source_client)
        for joint, state in zip(self.joints, states, strict=True):
            p.resetJointState(self.body, joint, state[0], physicsClientId=self.client)

    def close(self) -> None:
        """Disconnect the render client."""
        if self.client >= 0:
            p.disconnect(physicsClientId=self.client)
            self.client = -1


def nearer_of(
    gray: np.ndarray, depth: np.ndarray, under_gray: np.ndarray, under_depth: np.ndarray
) -> np.ndarray:
    """Per pixel, `gray` where its depth is nearer than `under_depth`, else `under_gray`."""
    out: np.ndarray = np.where(depth < under_depth, gray, under_gray)
    return out
