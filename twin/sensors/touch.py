"""The front touch sensor: the bumper's contact normal force against anything but the floor."""

from __future__ import annotations

from twin._pybullet import BulletClient
from twin.sensors.clearance import ObstacleClearance


class TouchSensor:
    """Closed when the bumper presses on a cube or a border with more than `threshold_n`.

    Given `clearance` (where no cube or border lies within the bumper's reach of the robot's
    centre) and the centre, a read there is open without asking the physics for contacts.
    """

    def __init__(
        self,
        physics: BulletClient,
        robot_id: int,
        bumper_link: int,
        floor_id: int,
        threshold_n: float,
        clearance: ObstacleClearance | None = None,
    ) -> None:
        self.physics = physics
        self.robot_id = robot_id
        self.bumper_link = bumper_link
        self.floor_id = floor_id
        self.threshold_n = threshold_n
        self.clearance = clearance
        self.reads = self.contact_queries = 0

    def force_n(self) -> float:
        """Total normal force on the bumper from the last physics step [N]."""
        contacts = self.physics.getContactPoints(bodyA=self.robot_id, linkIndexA=self.bumper_link)
        if not contacts:
            return 0.0
        return float(sum(c[9] for c in contacts if c[2] != self.floor_id))

    def read(self, centre_m: tuple[float, float] | None = None) -> bool:
        """Whether the switch is closed, given the robot's centre (x, y) [m] if known."""
        self.reads += 1
        clearance = self.clearance
        if centre_m is not None and clearance is not None and clearance.is_clear(*centre_m):
            return False  # nothing in reach: no contact, no force
        self.contact_queries += 1
        return self.force_n() > self.threshold_n
