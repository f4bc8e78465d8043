"""Radial lens distortion: the model, and its estimate from lines that are straight on the
floor (the plumb-line method: the k1, k2 that make the traced tape lines straightest)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

UNDISTORT_ITERATIONS = 12


@dataclass(frozen=True)
class Lens:
    """x_image = c + (x − c)·(1 + k1·ρ² + k2·ρ⁴), ρ the radius from the centre c over
    `scale_px` (half the image diagonal): k1 = k2 = 0 is a pinhole."""

    k1: float = 0.0
    k2: float = 0.0
    centre: tuple[float, float] = (0.0, 0.0)
    scale_px: float = 1.0

    @classmethod
    def for_image(cls, width: int, height: int, k1: float = 0.0, k2: float = 0.0) -> Lens:
        """A lens centred on a width × height image."""
        centre = ((width - 1) / 2, (height - 1) / 2)
        return cls(k1, k2, centre, float(np.hypot(width, height)) / 2)

    @property
    def is_pinhole(self) -> bool:
        """No distortion."""
        return self.k1 == 0.0 and self.k2 == 0.0

    def distort(self, points: np.ndarray) -> np.ndarray:
        """Ideal (pinhole) pixels (N, 2) → where the lens puts them."""
        if self.is_pinhole:
            return np.asarray(points, np.float64)
        c = np.array(self.centre)
        d = (np.asarray(points, np.float64) - c) / self.scale_px
        rho2 = (d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1])[..., None]
        out: np.ndarray = c + d * (1 + self.k1 * rho2 + self.k2 * rho2 * rho2) * self.scale_px
        return out

    def undistort(self, points: np.ndarray) -> np.ndarray:
        """Image pixels (N, 2) → ideal pixels (fixed-point inverse of `distort`)."""
        if self.is_pinhole:
            return np.asarray(points, np.float64)
        c = np.array(self.centre)
        seen = (np.asarray(points, np.float64) - c) / self.scale_px
        d = seen.copy()
        for _ in range(UNDISTORT_ITERATIONS):
            rho2 = (d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1])[..., None]
            d = seen / (1 + self.k1 * rho2 + self.k2 * rho2 * rho2)
        out: np.ndarray = c + d * self.scale_px
        return out


class _Lines:
    """Points of many lines in one array, for a fast straightness."""

    def __init__(self, lines: Sequence[np.ndarray]) -> None:
        self.points = np.concatenate(lines).astype(np.float64)
        self.labels = np.concatenate([np.full(len(pts), k) for k, pts in enumerate(lines)])
        self.counts = np.bincount(self.labels).astype(np.float64)

    def cost(self, lens: Lens) -> float:
        """Mean squared distance [px²] of the undistorted points from their lines."""
        return float(np.mean(self.residuals(lens) ** 2))

    def residuals(self, lens: Lens) -> np.ndarray:
        """Each undistorted point's distance [px] from its line's total-least-squares fit."""
        ideal = lens.undistort(self.points)
        x, y, labels, n = ideal[:, 0], ideal[:, 1], self.labels, self.counts
        mx, my = np.bincount(labels, x) / n, np.bincount(labels, y) / n
        dx, dy = x - mx[labels], y - my[labels]
        a, b, c = (np.bincount(labels, v) for v in (dx * dx, dx * dy, dy * dy))
        angle = 0.5 * np.arctan2(2 * b, a - c)  # the line's direction
        out: np.ndarray = np.abs(-np.sin(angle)[labels] * dx + np.cos(angle)[labels] * dy)
        return out

    def without(self, keep: np.ndarray) -> _Lines:
        """The same lines with only the points `keep` marks."""
        lines = [self.points[(self.labels == k) & keep] for k in range(len(self.counts))]
        return _Lines([pts for pts in lines if len(pts) >= 3])


def straightness(lens: Lens, lines: Sequence[np.ndarray]) -> float:
    """Mean squared distance [px²] of each line's points, undistorted, from its own best
    straight line (total least squares)."""
    return _Lines([pts for pts in lines if len(pts)]).cost(lens) if any(map(len, lines)) else 0.0


def estimate_lens(base: Lens, lines: Sequence[np.ndarray], k_max: float = 0.5) -> Lens:
    """The k1, k2 (|k| ≤ k_max) that make `lines` straightest: a coarse scan of k1 around
    `base`, then coordinate descent on k1 and k2 with a shrinking step."""
    usable = [pts for pts in lines if len(pts) >= 5]
    if len(usable) < 4:
        return base
    packed = _Lines(usable)
    pinhole = Lens(0.0, 0.0, base.centre, base.scale_px)
    residuals = packed.residuals(pinhole)
    trimmed = packed.without(residuals <= max(0.75, 4.0 * float(np.median(residuals))))
    if len(trimmed.counts) >= 4 and trimmed.cost(pinhole) < MIN_BENT_PX2:
        return pinhole  # straight already (the ideal camera): nothing to estimate
    lens = _descend(packed, base, k_max)
    for _ in range(2):  # drop points off their line (a cube's edge, a speck), fit again
        residuals = packed.residuals(lens)
        limit = max(0.75, 4.0 * float(np.median(residuals)))
        packed = packed.without(residuals <= limit)
        if len(packed.counts) < 4:
            return base
        lens = _descend(packed, lens, k_max)
    straight, bent = packed.cost(lens), packed.cost(pinhole)
    if bent < MIN_BENT_PX2 or straight > KEEP_SHARE * bent:
        return pinhole  # the lines are straight enough already: no lens to model
    return lens


MIN_BENT_PX2 = 0.05  # lines straighter than this (mean squared px) need no lens model
KEEP_SHARE = 0.7  # a lens must take off 30% of the lines' bending to be kept


def _descend(packed: _Lines, base: Lens, k_max: float) -> Lens:
    def cost(k1: float, k2: float) -> float:
        return packed.cost(Lens(k1, k2, base.centre, base.scale_px))

    k1s = np.linspace(-k_max, k_max, 21)
    k1 = float(min(k1s, key=lambda k: cost(float(k), 0.0)))
    k2 = 0.0
    best = cost(k1, k2)
    step = 2 * k_max / 20
    while step > 5e-4:
        improved = False
        for dk1, dk2 in ((step, 0), (-step, 0), (0, step), (0, -step)):
            c1, c2 = k1 + dk1, k2 + dk2
            if abs(c1) > k_max or abs(c2) > k_max:
                continue
            value = cost(c1, c2)
            if value < best:
                k1, k2, best, improved = c1, c2, value, True
        if not improved:
            step /= 2
    return Lens(k1, k2, base.centre, base.scale_px)
