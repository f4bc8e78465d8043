"""Peng & Williams online Q(λ) with a history list of live traces (the paper's Q(λ))."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from learners.base import Info, TabularLearner
from learners.traces import (
    TraceKind,
    check_lambda,
    check_trace_kind,
    pairs_from_json,
    pairs_to_json,
)


class PengQLambda(TabularLearner):
    """Online Q(λ) (Machine Learning 22:283–290, 1996); traces are never cut.

    Each step, with e' = r + γV(s') − Q(s,a) and e = r + γV(s') − V(s): every pair in the
    history list decays (l ← γλ l) and moves by α e l; then Q(s,a) += α e'; then the pair's
    trace grows by 1 (accumulating) or is set to 1 (replacing, which also clears the other
    actions of s). Pairs whose trace falls below `trace_threshold` leave the list. Its cost
    per step grows with the list's length.

    Args:
        n_states, n_actions, rng, alpha, gamma, q0: as `TabularLearner`'s.
        lam: λ, the trace decay (0 to 1).
        trace_threshold: a pair whose trace falls below it leaves the history list.
        traces: "accumulating" or "replacing" eligibility traces.
    """

    name = "q-lambda"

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
        self.history: dict[tuple[int, int], float] = {}

    def update(
        self,
        state: int,
        action: int,
        reward: float,
        next_state: int,
        terminated: bool,
        info: Info | None = None,
    ) -> None:
        """Apply e to every live trace, e' to (s, a), then bump the trace of (s, a)."""
        q = self.q
        target = reward if terminated else reward + self.gamma * max(q[next_state])
        e_prime = target - q[state][action]
        step = self.alpha * (target - max(q[state]))
        phi = self.phi
        history = self.history
        threshold = self.trace_threshold
        dead = []
        for key in history:
            trace = history[key] * phi
            history[key] = trace
            q[key[0]][key[1]] += step * trace
            if trace < threshold:
                dead.append(key)
        for key in dead:
            del history[key]
        q[state][action] += self.alpha * e_prime
        pair = (state, action)
        if self.traces_kind == "replacing":
            for b in range(self.n_actions):
                history.pop((state, b), None)
            history[pair] = 1.0
        else:
            history[pair] = history.get(pair, 0.0) + 1.0

    def end_trial(self) -> None:
        """Traces reset at the end of each trial."""
        self.history.clear()

    def state_dict(self) -> dict[str, Any]:
        """Q, random stream and the live traces."""
        return {**super().state_dict(), "history": pairs_to_json(self.history)}

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore Q, random stream and traces."""
        super().load_state_dict(state)
        self.history = pairs_from_json(state["history"])
