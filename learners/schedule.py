"""The paper's exploration schedule: ε starts at 0.9 and drops 0.05 per found path to 0.1."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass
class EpsilonSchedule:
    """ε = max(floor, start − step × successes); counted, so no floating-point drift."""

    start: float = 0.9
    step: float = 0.05
    floor: float = 0.1
    successes: int = field(default=0)

    def __post_init__(self) -> None:
        for name in ("start", "step", "floor"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"epsilon {name} {value} is out of range (allowed: 0.0 to 1.0)")
        if self.floor > self.start:
            raise ValueError(f"epsilon floor {self.floor} is above the start {self.start}")

    @property
    def value(self) -> float:
        """The current ε."""
        return max(self.floor, round(self.start - self.step * self.successes, 12))

    def on_trial_end(self, success: bool) -> None:
        """Lower ε after a trial that found the goal."""
        if success:
            self.successes += 1

    def state_dict(self) -> dict[str, Any]:
        """JSON-ready state."""
        return {
            "start": self.start,
            "step": self.step,
            "floor": self.floor,
            "successes": self.successes,
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore from `state_dict()`."""
        self.start, self.step, self.floor = state["start"], state["step"], state["floor"]
        self.successes = int(state["successes"])

    def values_for(self, trials: int) -> list[float]:
        """The ε in force during each of `trials` successful trials from a fresh schedule."""
        return [max(self.floor, round(self.start - self.step * k, 12)) for k in range(trials)]
