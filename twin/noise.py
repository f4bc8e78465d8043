"""Buffered random draws for the twin's per-tick noise (one stream per noise source)."""

from __future__ import annotations

import numpy as np

_BLOCK = 4096


class NoiseStream:
    """Standard normals and uniforms from one seeded Generator, drawn a block at a time."""

    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng
        self._normals: list[float] = []
        self._uniforms: list[float] = []

    def normal(self) -> float:
        """One standard normal."""
        if not self._normals:
            self._normals = self.rng.standard_normal(_BLOCK).tolist()
        return self._normals.pop()

    def uniform(self) -> float:
        """One uniform number in [0, 1)."""
        if not self._uniforms:
            self._uniforms = self.rng.random(_BLOCK).tolist()
        return self._uniforms.pop()
