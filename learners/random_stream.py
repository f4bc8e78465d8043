"""Buffered uniform draws from a numpy Generator, with an exactly restorable state."""

from __future__ import annotations

import copy
from typing import Any

import numpy as np

_BLOCK = 1024


class RandomStream:
    """Uniform numbers in [0, 1) drawn from `rng` a block at a time.

    Drawing per call from numpy costs far more than one tabular update, so draws come in
    blocks. `state_dict()` records the generator state before the current block and the
    position in it, so a restored stream continues with exactly the same numbers.
    """

    def __init__(self, rng: np.random.Generator, block: int = _BLOCK) -> None:
        self._rng = rng
        self._block = block
        self._buffer: list[float] = []
        self._pos = 0
        self._state_before_block: dict[str, Any] = dict(copy.deepcopy(rng.bit_generator.state))

    def _refill(self) -> None:
        self._state_before_block = dict(copy.deepcopy(self._rng.bit_generator.state))
        self._buffer = self._rng.random(self._block).tolist()
        self._pos = 0

    def uniform(self) -> float:
        """The next number in [0, 1)."""
        if self._pos == len(self._buffer):
            self._refill()
        u = self._buffer[self._pos]
        self._pos += 1
        return u

    def below(self, n: int) -> int:
        """A uniform integer in [0, n)."""
        return int(self.uniform() * n)

    def state_dict(self) -> dict[str, Any]:
        """JSON-ready state: generator state before the block, position, whether filled."""
        return {
            "bit_generator": copy.deepcopy(self._state_before_block),
            "pos": self._pos,
            "filled": bool(self._buffer),
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore a state from `state_dict()`; the following draws repeat exactly."""
        self._rng.bit_generator.state = copy.deepcopy(state["bit_generator"])
        if state["filled"]:
            self._refill()
            self._pos = int(state["pos"])
        else:
            self._buffer = []
            self._pos = 0
            self._state_before_block = copy.deepcopy(state["bit_generator"])
