"""Where a run's time goes: the simulated and the wall seconds of each phase of the loop
(paper Fig. 6), summed over the run; JSON-ready for checkpoints."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, TypeVar

PHASES = ("sense", "vision", "learner", "link", "motion", "correction", "return")
T = TypeVar("T")


def _zeros() -> dict[str, float]:
    return dict.fromkeys(PHASES, 0.0)


@dataclass
class PhaseTimes:
    """Seconds of robot (simulated or real) time and of the host's wall clock, per phase."""

    sim_s: dict[str, float] = field(default_factory=_zeros)
    wall_s: dict[str, float] = field(default_factory=_zeros)

    def timed(self, phase: str, clock_s: Callable[[], float], action: Callable[[], T]) -> T:
        """Run `action`, adding the robot time (`clock_s`, the link's) and wall time it took
        to `phase`."""
        sim0, wall0 = clock_s(), time.perf_counter()
        result = action()
        self.add(phase, clock_s() - sim0, time.perf_counter() - wall0)
        return result

    def add(self, phase: str, sim_s: float, wall_s: float = 0.0) -> None:
        """Add seconds to `phase`."""
        self.sim_s[phase] += sim_s
        self.wall_s[phase] += wall_s

    def per_step(self, steps: int) -> dict[str, dict[str, float]]:
        """Mean seconds a step, per phase (the summary's `timing`)."""
        return {
            "sim_s_per_step": {k: self.sim_s[k] / steps for k in PHASES},
            "wall_s_per_step": {k: self.wall_s[k] / steps for k in PHASES},
        }

    def robot_s(self) -> float:
        """All robot time spent."""
        return sum(self.sim_s.values())

    def state_dict(self) -> dict[str, Any]:
        """JSON-ready copy (the loop state's `phase_sim_s` and `phase_wall_s`)."""
        return {"phase_sim_s": dict(self.sim_s), "phase_wall_s": dict(self.wall_s)}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> PhaseTimes:
        """Inverse of `state_dict`."""
        return cls(
            {k: float(v) for k, v in data["phase_sim_s"].items()},
            {k: float(v) for k, v in data["phase_wall_s"].items()},
        )
