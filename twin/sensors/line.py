"""The line sensor: three emitter/collector pairs reading the floor's reflectance."""

from __future__ import annotations

import math
from dataclasses import dataclass

from twin.floor_pattern import FloorPattern
from twin.noise import NoiseStream
from twin.params import LineParams


@dataclass(frozen=True)
class LineReading:
    """Left, middle, right pairs: ADC counts and whether each sees tape."""

    counts: tuple[int, int, int]
    detected: tuple[bool, bool, bool]


class LineSensor:
    """Reads the floor pattern under each pair's spot (rays cannot see paint)."""

    def __init__(
        self,
        params: LineParams,
        pattern: FloorPattern,
        noise: NoiseStream,
        noise_scale: float = 1.0,
    ) -> None:
        self.params = params
        self.pattern = pattern
        self.noise = noise
        self.noise_scale = noise_scale
        self.offsets = (
            (params.forward_m, params.spacing_m),
            (params.forward_m, 0.0),
            (params.forward_m, -params.spacing_m),
        )

    def read(self, x_m: float, y_m: float, yaw_rad: float) -> LineReading:
        """The three readings with the robot at the given pose."""
        prm = self.params
        c, s = math.cos(yaw_rad), math.sin(yaw_rad)
        counts, detected = [], []
        sigma = prm.noise_counts * self.noise_scale
        for forward, left in self.offsets:
            sx = x_m + c * forward - s * left
            sy = y_m + s * forward + c * left
            white = self.pattern.white_fraction(sx, sy, prm.spot_radius_m)
            value = prm.black_counts + (prm.white_counts - prm.black_counts) * white
            if sigma > 0:
                value += sigma * self.noise.normal()
            level = round(max(0.0, min(255.0, value)))
            counts.append(level)
            detected.append(level >= prm.threshold_counts)
        return LineReading(
            (counts[0], counts[1], counts[2]), (detected[0], detected[1], detected[2])
        )
