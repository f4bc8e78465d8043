"""The twin's virtual clock: simulated time advances only with physics steps."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from mazelab.state_keys import by_name


class VirtualClock:
    """Simulated seconds since the twin started; `advance` is the only way time moves."""

    def __init__(self) -> None:
        self._ticks = 0
        self._tick_s = 0.0
        self._offset_s = 0.0

    def configure(self, tick_s: float) -> None:
        """Set the length of one tick [s]."""
        self._offset_s = self.now_s
        self._ticks = 0
        self._tick_s = tick_s

    @property
    def now_s(self) -> float:
        """Simulated time [s] (ticks are counted, so it does not drift)."""
        return self._offset_s + self._ticks * self._tick_s

    def tick(self) -> None:
        """Advance one tick."""
        self._ticks += 1

    def advance_s(self, seconds: float) -> None:
        """Advance by a span that is not a physics step (link airtime, waiting)."""
        self._offset_s += seconds

    def state_dict(self) -> dict[str, float]:
        """The clock exactly, JSON-ready: ticks, the tick's length [s] and the offset [s]."""
        return {"ticks": self._ticks, "tick_s": self._tick_s, "offset_s": self._offset_s}

    def load_state_dict(self, state: Mapping[str, float] | Sequence[float]) -> None:
        """Inverse of `state_dict` (also 0.10.0's list: [ticks, tick_s, offset_s])."""
        state = by_name(state, ("ticks", "tick_s", "offset_s"))
        self._ticks = int(state["ticks"])
        self._tick_s, self._offset_s = float(state["tick_s"]), float(state["offset_s"])
