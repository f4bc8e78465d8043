"""The twin's overhead camera as a Camera source, with a camera's timing on the twin's clock."""

from __future__ import annotations

import math

import numpy as np

from twin.world import TwinWorld


class TwinCamera:
    """Frames of a TwinWorld's overhead camera (with its lens noise).

    A grab waits on the virtual clock for the camera's next frame (`camera_fps`) and is
    charged the host's detection time (`detection_cost_s`), so the robot's time per step
    has an honest vision share, as the paper's Fig. 6 does.
    """

    def __init__(self, world: TwinWorld) -> None:
        self.world = world
        self.frames = 0

    def grab(self) -> np.ndarray:
        """The next frame of the scene, as the camera delivers it."""
        clock, config = self.world.clock, self.world.config
        period_s = 1.0 / config.camera_fps
        now_s = clock.now_s
        next_frame_s = math.floor(now_s / period_s + 1.0) * period_s
        clock.advance_s(next_frame_s - now_s + config.detection_cost_s)
        self.frames += 1
        return self.world.camera_frame()

    def close(self) -> None:
        """Nothing to release (the world belongs to its owner)."""
