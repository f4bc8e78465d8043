"""Twin fixtures: small mazes built for one sensor check each."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from twin.ir_probe import probe_maze
from twin.world import TwinConfig, TwinWorld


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
