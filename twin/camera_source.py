"""The twin's overhead camera as a Camera source."""

from __future__ import annotations

import numpy as np

from twin.world import TwinWorld


class TwinCamera:
    """Frames of a TwinWorld's overhead camera (with its lens noise)."""

    def __init__(self, world: TwinWorld) -> None:
        self.world = world
        self.frames = 0

    def grab(self) -> np.ndarray:
        """One frame of the scene as it is now."""
        self.frames += 1
        return self.world.camera_frame()

    def close(self) -> None:
        """Nothing to release (the world belongs to its owner)."""
