"""Wire a twin robot to the host: world, the robot's C firmware core and the simulated link."""

from __future__ import annotations

from dataclasses import dataclass

from mazelab.maze.model import Maze
from mazelab.seeding import make_rng
from twin.core_firmware import CoreFirmware
from twin.sim_link import LinkFaults, SimulatedLink
from twin.world import TwinConfig, TwinWorld


@dataclass
class TwinRobot:
    """Everything behind the link, kept for the camera, the evaluation and fault tests."""

    world: TwinWorld
    firmware: CoreFirmware
    link: SimulatedLink

    def close(self) -> None:
        """Release the PyBullet client."""
        self.world.close()


def twin_robot(
    maze: Maze,
    config: TwinConfig | None = None,
    *,
    baud: int = 300,
    faults: LinkFaults | None = None,
) -> TwinRobot:
    """A twin robot behind an in-process link; seeds derive from `config.seed`."""
    config = config or TwinConfig()
    world = TwinWorld(maze, config)
    firmware = CoreFirmware(world, make_rng(config.seed, "twin/boot"))
    link = SimulatedLink(
        world, firmware, make_rng(config.seed, "twin/link"), baud=baud, faults=faults
    )
    return TwinRobot(world, firmware, link)
