"""IR proximity sensors: a cone of rays whose return depends on distance, incidence angle,
reflectance and roughness (rough surfaces scatter: weaker, more variable, dropouts)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from twin._pybullet import BulletClient
from twin.noise import NoiseStream
from twin.params import IrParams, SurfaceParams

SENSOR_AZIMUTHS_RAD = (0.0, -math.pi / 2, math.pi, math.pi / 2)
"""Front, right, back, left, in the robot frame (x forward, y left)."""
MAX_COUNTS = 255


@dataclass(frozen=True)
class IrReading:
    """Four sensors relative to the robot's heading: front, right, back, left."""

    counts: tuple[int, int, int, int]
    detected: tuple[bool, bool, bool, bool]


def ray_pattern(params: IrParams) -> list[tuple[float, float, float]]:
    """(horizontal offset [rad], vertical offset [rad], weight) of each ray of one sensor."""
    cone = params.cone_half_angle_rad
    offsets = [(0.0, 0.0)]
    ring = [(cone / 2, k * math.pi / 2) for k in range(4)]
    ring += [(cone, math.pi / 4 + k * math.pi / 2) for k in range(4)]
    for radius, angle in ring[: max(0, params.rays - 1)]:
        offsets.append((radius * math.cos(angle), radius * math.sin(angle)))
    return [(h, v, math.exp(-((h * h + v * v) / params.beam_sigma_rad**2))) for h, v in offsets]


class IrSensors:
    """The four IR sensors of one robot, cast together in one `rayTestBatch` in `physics`: the
    maze without the robot (`twin.ray_scene`; the robot never blocks its own rays), whose
    bodies `surface_of_body` names."""

    def __init__(
        self,
        physics: BulletClient,
        params: IrParams,
        surfaces: dict[str, SurfaceParams],
        surface_of_body: dict[int, str],
        noise: NoiseStream,
        noise_scale: float = 1.0,
        roughness_scale: float = 1.0,
    ) -> None:
        self.physics = physics
        self.params = params
        self.surfaces = surfaces
        self.surface_of_body = surface_of_body
        self.noise = noise
        self.noise_scale = noise_scale
        self.roughness_scale = roughness_scale
        self.pattern = ray_pattern(params)
        self.weight_sum = sum(w for _, _, w in self.pattern)
        self.gain = (params.threshold_counts - params.ambient_counts) / self.reference_signal(
            surfaces["smooth"], params.detection_range_m
        )
        self.rays_cast = 0
        self._last_pose: tuple[float, float, float] | None = None
        self._last_hits: list[tuple] = []  # type: ignore[type-arg]
        self._last_dirs: list[tuple[float, float, float]] = []

    def reference_signal(self, surface: SurfaceParams, distance_m: float) -> float:
        """Noise-free signal from a flat wall facing the sensor at `distance_m`."""
        total = 0.0
        for h, v, w in self.pattern:
            off_axis = math.acos(math.cos(h) * math.cos(v))
            d = distance_m / max(math.cos(off_axis), 1e-9)
            if d > self.params.max_range_m:
                continue
            total += w * self._ray_return(surface, d, math.cos(off_axis), 0.0)
        return total / self.weight_sum

    def _ray_return(
        self, surface: SurfaceParams, d: float, cos_incidence: float, tilt: float
    ) -> float:
        angle = math.acos(max(-1.0, min(1.0, cos_incidence))) + tilt
        c = math.cos(angle)
        if c <= 0.0:
            return 0.0
        returned: float = surface.reflectance * c**surface.exponent
        return returned / (d + self.params.distance_offset_m) ** 2

    def read(self, x_m: float, y_m: float, yaw_rad: float) -> IrReading:
        """Cast every ray from the robot at the given pose and form the four readings (the
        rays again only when the robot has moved since the last cast: the maze does not
        move, so the same pose meets the same surfaces — a SENSE right after a move's reply
        costs no rays; the noise is drawn afresh every time)."""
        prm = self.params
        pose = (x_m, y_m, yaw_rad)
        if pose != self._last_pose:
            self._last_hits, self._last_dirs = self._cast(x_m, y_m, yaw_rad)
            self._last_pose = pose
        hits, dirs = self._last_hits, self._last_dirs
        n = len(self.pattern)
        counts, detected = [], []
        for k in range(4):
            signal = self._signal(hits[k * n : (k + 1) * n], dirs[k * n : (k + 1) * n])
            value = round(max(0.0, min(MAX_COUNTS, signal)))
            counts.append(value)
            detected.append(value >= prm.threshold_counts)
        return IrReading(
            (counts[0], counts[1], counts[2], counts[3]),
            (detected[0], detected[1], detected[2], detected[3]),
        )

    def _cast(
        self, x_m: float, y_m: float, yaw_rad: float
    ) -> tuple[list[tuple], list[tuple[float, float, float]]]:  # type: ignore[type-arg]
        """Every ray's hit and direction from the robot at the given pose."""
        prm = self.params
        froms, tos, dirs = [], [], []
        for azimuth in SENSOR_AZIMUTHS_RAD:
            a = yaw_rad + azimuth
            origin = (
                x_m + prm.mount_radius_m * math.cos(a),
                y_m + prm.mount_radius_m * math.sin(a),
                prm.mount_height_m,
            )
            for h, v, _ in self.pattern:
                direction = (
                    math.cos(v) * math.cos(a + h),
                    math.cos(v) * math.sin(a + h),
                    math.sin(v),
                )
                froms.append(origin)
                tos.append(
                    (
                        origin[0] + direction[0] * prm.max_range_m,
                        origin[1] + direction[1] * prm.max_range_m,
                        origin[2] + direction[2] * prm.max_range_m,
                    )
                )
                dirs.append(direction)
        self.rays_cast += len(froms)
        return self.physics.rayTestBatch(froms, tos), dirs

    def _signal(self, hits: list[tuple], dirs: list[tuple[float, float, float]]) -> float:  # type: ignore[type-arg]
        scale = self.noise_scale
        total = 0.0
        spread = 0.0
        for (uid, _, fraction, _, normal), direction, (_, _, w) in zip(
            hits, dirs, self.pattern, strict=True
        ):
            if uid < 0:
                continue
            surface = self.surfaces.get(self.surface_of_body.get(uid, ""), None)
            if surface is None:
                continue
            roughness = self.roughness_scale if surface.name == "rough" else 1.0
            dropout = surface.dropout * scale * roughness
            if dropout > 0 and self.noise.uniform() < min(1.0, dropout):
                continue
            tilt = 0.0
            if scale > 0 and surface.normal_sigma_rad > 0:
                tilt = self.noise.normal() * surface.normal_sigma_rad * scale * roughness
            cos_incidence = -(
                direction[0] * normal[0] + direction[1] * normal[1] + direction[2] * normal[2]
            )
            d = fraction * self.params.max_range_m
            total += w * self._ray_return(surface, d, cos_incidence, tilt)
            spread = max(spread, surface.reading_sigma * roughness)
        signal = total / self.weight_sum
        if scale > 0:
            sigma = spread * scale
            if sigma > 0:
                signal *= math.exp(sigma * self.noise.normal() - sigma * sigma / 2)
            noise = self.params.additive_noise_counts * scale * self.noise.normal()
        else:
            noise = 0.0
        return self.params.ambient_counts + self.gain * signal + noise
