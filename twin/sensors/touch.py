"""The front touch sensor: the bumper's contact normal force against anything but the floor."""

from __future__ import annotations

from twin._pybullet import BulletClient


class TouchSensor:
    """Closed when the bumper presses on a cube or a border with more than `threshold_n`."""

    def __init__(
        self,
        physics: BulletClient,
        robot_id: int,
        bumper_link: int,
        floor_id: int,
        threshold_n: float,
    ) -> None:
        self.physics = physics
        self.robot_id = robot_id
        self.bumper_link = bumper_link
        self.floor_id = floor_id
        self.threshold_n = threshold_n

    def force_n(self) -> float:
        """Total normal force on the bumper from the last physics step [N]."""
        contacts = self.physics.getContactPoints(bodyA=self.robot_id, linkIndexA=self.bumper_link)
        if not contacts:
            return 0.0
        return float(sum(c[9] for c in contacts if c[2] != self.floor_id))

    def read(self) -> bool:
        """Whether the switch is closed."""
        return self.force_n() > self.threshold_n
