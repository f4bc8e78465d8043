"""Twin fixtures: small mazes built for one sensor check each."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from mazelab.maze import Maze, Obstacle
from twin.world import TwinConfig, TwinWorld


def probe_maze(surface: str = "smooth") -> Maze:
    """A 7x3 corridor with one cube at the north end of the middle column."""
    return Maze(7, 3, (6, 1), ((6, 0),), (Obstacle((0, 1), surface),))  # type: ignore[arg-type]


@pytest.fixture
def smooth_world() -> Iterator[TwinWorld]:
    world = TwinWorld(probe_maze("smooth"), TwinConfig(seed=7))
    yield world
    world.close()


@pytest.fixture
def rough_world() -> Iterator[TwinWorld]:
    world = TwinWorld(probe_maze("rough"), TwinConfig(seed=7))
    yield world
    world.close()
