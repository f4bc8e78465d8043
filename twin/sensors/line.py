"""The line sensor: three emitter/collector pairs reading the floor's reflectance."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from mazelab.state_keys import by_name
from twin.floor_pattern import FloorPattern
from twin.noise import NoiseStream
from twin.params import LineParams


@dataclass(frozen=True)
class LineReading:
    """Left, middle, right pairs: ADC counts and whether each sees tape."""

    counts: tuple[int, int, int]
    detected: tuple[bool, bool, bool]


class LineSensor:
    """Reads the floor pattern under each pair's spot (rays cannot see paint).

    With `miss_rate` > 0 a tape crossing goes unseen with that probability (dust on the tape
    or a flickering emitter): from the moment a spot first reaches the tape until every spot
    has left it, the pairs read bare floor. The firmware then loses count of the cells — the
    drift the camera has to catch.
    """

    def __init__(
        self,
        params: LineParams,
        pattern: FloorPattern,
        noise: NoiseStream,
        noise_scale: float = 1.0,
        miss_rate: float = 0.0,
        miss_draws: NoiseStream | None = None,
    ) -> None:
        self.params = params
        self.pattern = pattern
        self.noise = noise
        self.noise_scale = noise_scale
        self.miss_rate = miss_rate
        self.miss_draws = miss_draws
        self.crossing = False  # a spot is on tape
        self.blind = False  # ... and this crossing goes unseen
        self.missed = 0

    def read(self, x_m: float, y_m: float, yaw_rad: float) -> LineReading:
        """The three readings with the robot at the given pose."""
        counts = self.counts(x_m, y_m, yaw_rad)
        threshold = self.params.threshold_counts
        detected = (counts[0] >= threshold, counts[1] >= threshold, counts[2] >= threshold)
        return LineReading(counts, detected)

    def counts(self, x_m: float, y_m: float, yaw_rad: float) -> tuple[int, int, int]:
        """The three pairs' ADC counts (left, middle, right) with the robot at the given
        pose: what the firmware reads every control tick of a drive."""
        prm = self.params
        c, s = math.cos(yaw_rad), math.sin(yaw_rad)
        ahead_x, ahead_y = x_m + c * prm.forward_m, y_m + s * prm.forward_m
        aside_x, aside_y = s * prm.spacing_m, c * prm.spacing_m  # to the left pair
        whites = self.pattern.white_fractions(
            (
                (ahead_x - aside_x, ahead_y + aside_y),
                (ahead_x, ahead_y),
                (ahead_x + aside_x, ahead_y - aside_y),
            ),
            prm.spot_radius_m,
        )
        if self.miss_rate > 0:
            whites = self._maybe_blind(whites)
        sigma = prm.noise_counts * self.noise_scale
        black, span = prm.black_counts, prm.white_counts - prm.black_counts
        values = [black + span * white for white in whites]
        if sigma > 0:
            values = [v + sigma * n for v, n in zip(values, self.noise.normals(3), strict=True)]
        left, middle, right = (round(0.0 if v < 0.0 else 255.0 if v > 255.0 else v) for v in values)
        return (left, middle, right)

    def state_dict(self) -> dict[str, Any]:
        """The missed crossings' state, JSON-ready: the draws, whether a spot is on tape and
        that crossing unseen, and how many went unseen."""
        draws = None if self.miss_draws is None else self.miss_draws.state_dict()
        return {
            "miss_draws": draws, "crossing": self.crossing, "blind": self.blind,
            "missed": self.missed,
        }  # fmt: skip

    def load_state_dict(self, state: Mapping[str, Any] | Sequence[Any]) -> None:
        """Inverse of `state_dict` (also 0.10.0's list: [draws, crossing, blind, missed])."""
        state = by_name(state, ("miss_draws", "crossing", "blind", "missed"))
        if self.miss_draws is not None and state["miss_draws"] is not None:
            self.miss_draws.load_state_dict(state["miss_draws"])
        self.crossing, self.blind = bool(state["crossing"]), bool(state["blind"])
        self.missed = int(state["missed"])

    def _maybe_blind(self, whites: list[float]) -> list[float]:
        on_tape = any(w > 0.0 for w in whites)
        if on_tape and not self.crossing:
            assert self.miss_draws is not None
            self.blind = self.miss_draws.uniform() < self.miss_rate
            self.missed += self.blind
        self.crossing = on_tape
        if not on_tape:
            self.blind = False
        return [0.0, 0.0, 0.0] if self.blind else whites
