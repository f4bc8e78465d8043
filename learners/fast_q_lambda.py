"""Fast online Q(λ) (Wiering & Schmidhuber, Machine Learning 33:105–115, 1998)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from learners.base import Info, TabularLearner
from learners.traces import TraceKind, check_lambda, check_trace_kind


class FastQLambda(TabularLearner):
    """Peng & Williams Q(λ) computed lazily, O(|A|) per step.

    With φ = γλ, the trace of a pair is l = φ^t · l'(s, a) and the accumulated error is
    Δ = Σ e_i φ^i; a pair's Q catches up (`local update`: Q += α (Δ − δ(s,a)) l') only when it
    is read. When φ^t falls below `rescale_threshold`, every live pair is settled and
    rescaled (l' ← l' φ^t), pairs with l' below `drop_threshold` leave the history, and
    Δ, φ^t restart at 0, 1. The two thresholds are separate: rescaling too late loses
    precision, dropping too early changes the result.

    The names of the paper's quantities: `phi` is φ, `phi_t` φ^t, `big_delta` Δ, `lp[s][a]`
    l'(s, a), `dl[s][a]` δ(s, a) (the Δ a pair last caught up to), `history` the pairs with a
    live trace.

    Args:
        n_states, n_actions, rng: the table's size and the exploration's random stream.
        alpha, gamma, q0: step size, discount and the initial Q value.
        lam: λ, the trace decay (0 to 1).
        rescale_threshold: settle and rescale every live pair when φ^t falls below it.
        drop_threshold: at a rescale, forget the pairs whose l' is below it.
        traces: "accumulating" or "replacing" eligibility traces.
    """

    name = "fast-q-lambda"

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
        rescale_threshold: float = 1e-6,
        drop_threshold: float = 1e-4,
        traces: str = "accumulating",
    ) -> None:
        super().__init__(n_states, n_actions, rng, alpha=alpha, gamma=gamma, q0=q0)
        self.lam = check_lambda(lam)
        self.phi = self.gamma * self.lam
        if not 0.0 < rescale_threshold < 1.0:
            raise ValueError(f"rescale_threshold {rescale_threshold} (allowed: 0 < x < 1)")
        self.rescale_threshold = float(rescale_threshold)
        self.drop_threshold = float(drop_threshold)
        self.traces_kind: TraceKind = check_trace_kind(traces)
        self.lp: list[list[float]] = [[0.0] * n_actions for _ in range(n_states)]
        self.dl: list[list[float]] = [[0.0] * n_actions for _ in range(n_states)]
        self.history: dict[tuple[int, int], None] = {}
        self.big_delta = 0.0
        self.phi_t = 1.0

    def _settle_row(self, state: int) -> list[float]:
        row, lp = self.q[state], self.lp[state]
        if not any(lp):
            # No live trace: nothing to catch up, and δ only matters once a trace starts,
            # which `_settle(state, action)` prepares.
            return row
        dl, delta, alpha = self.dl[state], self.big_delta, self.alpha
        for a in range(self.n_actions):
            trace = lp[a]
            if trace != 0.0:
                row[a] += alpha * (delta - dl[a]) * trace
            dl[a] = delta
        return row

    def _settle(self, state: int, action: int) -> None:
        trace = self.lp[state][action]
        if trace != 0.0:
            self.q[state][action] += self.alpha * (self.big_delta - self.dl[state][action]) * trace
        self.dl[state][action] = self.big_delta

    def row(self, state: int) -> list[float]:
        """Q(s, ·) brought up to date (the local update of every action of s)."""
        return self._settle_row(state)

    def q_table(self) -> np.ndarray:
        """The up-to-date Q table, computed without touching the lazy state."""
        table = np.array(self.q, dtype=np.float64)
        for s, a in self.history:
            table[s, a] += self.alpha * (self.big_delta - self.dl[s][a]) * self.lp[s][a]
        return table

    def update(
        self,
        state: int,
        action: int,
        reward: float,
        next_state: int,
        terminated: bool,
        info: Info | None = None,
    ) -> None:
        """The global update of Wiering & Schmidhuber (steps 1–6)."""
        q, alpha = self.q, self.alpha
        settled_next = 0.0 if terminated else max(self._settle_row(next_state))
        target = reward + self.gamma * settled_next
        row = self._settle_row(state)
        e_prime = target - row[action]
        e = target - max(row)
        self.phi_t *= self.phi
        self.big_delta += e * self.phi_t
        self._settle(state, action)
        q[state][action] += alpha * e_prime
        lp = self.lp[state]
        if self.traces_kind == "replacing":
            for b in range(self.n_actions):
                if b != action and lp[b] != 0.0:
                    self._settle(state, b)
                    lp[b] = 0.0
                    self.history.pop((state, b), None)
            lp[action] = 1.0 / self.phi_t
        else:
            lp[action] += 1.0 / self.phi_t
        self.history[(state, action)] = None
        if self.phi_t < self.rescale_threshold:
            self._rescale()

    def _rescale(self) -> None:
        phi_t, drop = self.phi_t, self.drop_threshold
        for s, a in list(self.history):
            self._settle(s, a)
            trace = self.lp[s][a] * phi_t
            if trace < drop:
                trace = 0.0
                del self.history[(s, a)]
            self.lp[s][a] = trace
            self.dl[s][a] = 0.0
        self.big_delta = 0.0
        self.phi_t = 1.0

    def end_trial(self) -> None:
        """Settle every live pair and clear the traces."""
        for s, a in self.history:
            self._settle(s, a)
            self.lp[s][a] = 0.0
            self.dl[s][a] = 0.0
        self.history.clear()
        self.big_delta = 0.0
        self.phi_t = 1.0

    def live_traces(self) -> int:
        """How many pairs have a live trace."""
        return len(self.history)

    def state_dict(self) -> dict[str, Any]:
        """The raw lazy state (nothing is settled, so a restore continues bit for bit)."""
        return {
            **super().state_dict(),
            "lp": [list(r) for r in self.lp],
            "dl": [list(r) for r in self.dl],
            "history": [list(k) for k in self.history],
            "big_delta": self.big_delta,
            "phi_t": self.phi_t,
        }

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore the raw lazy state."""
        super().load_state_dict(state)
        self.lp = [[float(v) for v in r] for r in state["lp"]]
        self.dl = [[float(v) for v in r] for r in state["dl"]]
        self.history = {(int(s), int(a)): None for s, a in state["history"]}
        self.big_delta = float(state["big_delta"])
        self.phi_t = float(state["phi_t"])
