"""Watkins's Q(λ) (Sutton & Barto §12.10): traces cut after exploratory actions."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from learners.base import Info, Mask, TabularLearner
from learners.traces import (
    TraceKind,
    check_lambda,
    check_trace_kind,
    pairs_from_json,
    pairs_to_json,
)

_RENORMALISE_BELOW = 1e-100


class WatkinsQLambda(TabularLearner):
    """δ = r + γ max_b Q(s', b) − Q(s, a); every trace moves Q by α δ e.

    The decay (e ← γλ e) or the cut (e ← 0) depends on whether the next action is greedy,
    which is known only when it is chosen: `act` settles it. An action that ties for the
    maximum counts as greedy. Traces are stored divided by a shared scale, so a decay is one
    multiplication; pairs whose trace falls below `trace_threshold` are dropped when next
    visited by the update loop.

    Args:
        n_states, n_actions, rng, alpha, gamma, q0: as `TabularLearner`'s.
        lam: λ, the trace decay (0 to 1).
        trace_threshold: a pair whose trace falls below it is dropped.
        traces: "accumulating" or "replacing" eligibility traces.
    """

    name = "watkins-q-lambda"

    def __init__(
        self,
        n_states: int,
        n_actions: int,
        rng: np.random.Generator,
        *,
        alpha: float = 0.5,
        gamma: float = 0.95,
        q0: float = 0.0,
        lam: float = 0.9,
        trace_threshold: float = 1e-4,
        traces: str = "accumulating",
    ) -> None:
        super().__init__(n_states, n_actions, rng, alpha=alpha, gamma=gamma, q0=q0)
        self.lam = check_lambda(lam)
        self.phi = self.gamma * self.lam
        self.trace_threshold = float(trace_threshold)
        self.traces_kind: TraceKind = check_trace_kind(traces)
        self.traces: dict[tuple[int, int], float] = {}
        self.scale = 1.0
        self._decay_pending = False

    def act(
        self, state: int, epsilon: float, mask: Mask | None = None, info: Info | None = None
    ) -> int:
        """Choose ε-greedily, then decay the traces (greedy choice) or cut them."""
        action = super().act(state, epsilon, mask, info)
        if self._decay_pending:
            row = self.q[state]
            self._settle(greedy=row[action] == max(row))
        return action

    def _settle(self, greedy: bool) -> None:
        """Decay every trace by γλ (one multiplication of the shared scale) or cut them all."""
        self._decay_pending = False
        if not greedy:
            self.traces.clear()
            self.scale = 1.0
            return
        self.scale *= self.phi
        if self.scale < _RENORMALISE_BELOW:
            scale = self.scale
            self.traces = {key: value * scale for key, value in self.traces.items()}
            self.scale = 1.0

    def trace(self, state: int, action: int) -> float:
        """The eligibility of a pair."""
        return self.traces.get((state, action), 0.0) * self.scale

    def update(
        self,
        state: int,
        action: int,
        reward: float,
        next_state: int,
        terminated: bool,
        info: Info | None = None,
    ) -> None:
        """Bump the trace of (s, a) and move every traced pair by α δ e."""
        if self._decay_pending:
            self._settle(greedy=True)
        q = self.q
        target = reward if terminated else reward + self.gamma * max(q[next_state])
        delta = target - q[state][action]
        pair = (state, action)
        traces, scale = self.traces, self.scale
        if self.traces_kind == "replacing":
            for b in range(self.n_actions):
                traces.pop((state, b), None)
            traces[pair] = 1.0 / scale
        else:
            traces[pair] = traces.get(pair, 0.0) + 1.0 / scale
        step = self.alpha * delta * scale
        below = self.trace_threshold / scale
        dead = []
        for key, stored in traces.items():
            if stored < below:
                dead.append(key)
            else:
                q[key[0]][key[1]] += step * stored
        for key in dead:
            del traces[key]
        self._decay_pending = not terminated

    def end_trial(self) -> None:
        """Traces reset at the end of each trial."""
        self.traces.clear()
        self.scale = 1.0
        self._decay_pending = False

    def state_dict(self) -> dict[str, Any]:
        """Q, random stream, traces and whether a decay is pending."""
        return {
            **super().state_dict(),
            "traces": pairs_to_json(self.traces),
            "scale": self.scale,
            "decay_pending": self._decay_pending,
        }

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore Q, random stream and traces."""
        super().load_state_dict(state)
        self.traces = pairs_from_json(state["traces"])
        self.scale = float(state["scale"])
        self._decay_pending = bool(state["decay_pending"])
