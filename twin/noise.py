"""Buffered random draws for the twin's per-tick noise (one stream per noise source)."""

from __future__ import annotations

import copy
from typing import Any

import numpy as np

_BLOCK = 4096


class _Buffered:
    """Blocks of draws from one generator, restorable from (state before block, position)."""

    def __init__(self, rng: np.random.Generator, draw: str) -> None:
        self.rng = rng
        self.draw = draw
        self.values: list[float] = []
        self.pos = 0
        self.state_before_block: dict[str, Any] = copy.deepcopy(dict(rng.bit_generator.state))

    def next(self) -> float:
        if self.pos == len(self.values):
            self.state_before_block = copy.deepcopy(dict(self.rng.bit_generator.state))
            block = (
                self.rng.standard_normal(_BLOCK)
                if self.draw == "normal"
                else self.rng.random(_BLOCK)
            )
            self.values = block.tolist()
            self.pos = 0
        value = self.values[self.pos]
        self.pos += 1
        return value

    def take(self, count: int) -> list[float]:
        """The next `count` draws, as `count` calls of `next` would give them."""
        end = self.pos + count
        if end <= len(self.values):
            taken = self.values[self.pos : end]
            self.pos = end
            return taken
        return [self.next() for _ in range(count)]

    def state_dict(self) -> dict[str, Any]:
        return {
            "state": copy.deepcopy(self.state_before_block),
            "pos": self.pos,
            "filled": bool(self.values),
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.rng.bit_generator.state = copy.deepcopy(state["state"])
        self.state_before_block = copy.deepcopy(state["state"])
        self.values, self.pos = [], 0
        if state["filled"]:
            self.pos = len(self.values)
            self.next()
            self.pos = int(state["pos"])


class NoiseStream:
    """Standard normals and uniforms from one seeded Generator, drawn a block at a time.

    Normals and uniforms come from two child generators spawned from `rng`, so that each
    buffer can be restored exactly from a compact state.
    """

    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng
        normal_rng, uniform_rng = rng.spawn(2)
        self._normals = _Buffered(normal_rng, "normal")
        self._uniforms = _Buffered(uniform_rng, "uniform")

    def normal(self) -> float:
        """One standard normal."""
        return self._normals.next()

    def normals(self, count: int) -> list[float]:
        """The next `count` standard normals (the same as `count` calls of `normal`)."""
        return self._normals.take(count)

    def uniform(self) -> float:
        """One uniform number in [0, 1)."""
        return self._uniforms.next()

    def state_dict(self) -> dict[str, Any]:
        """Compact, exact state of both buffers."""
        return {"normals": self._normals.state_dict(), "uniforms": self._uniforms.state_dict()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Inverse of `state_dict`."""
        self._normals.load_state_dict(state["normals"])
        self._uniforms.load_state_dict(state["uniforms"])
