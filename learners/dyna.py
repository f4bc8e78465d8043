"""DYNA with a priority queue: Q-learning plus prioritized planning from a learned model."""

from __future__ import annotations

import heapq
from collections.abc import Mapping
from typing import Any

import numpy as np

from learners.base import Info, TabularLearner

Pair = tuple[int, int]


class Dyna(TabularLearner):
    """The paper's DYNA (prioritized sweeping with a threshold).

    Per real step (x, a, y, r): a direct Q-learning update; the model remembers
    (x, a) → (y, r); x is remembered as a predecessor of y; if p = |r + γV(y) − Q(x, a)| ≥ δ
    the pair is queued with priority p. Then up to `planning_steps` times: pop the
    highest-priority pair, update it from the model, and queue each predecessor of its
    state whose priority reaches δ (a queued pair keeps the higher priority).
    As in the paper, p is the error left after the direct update: with α = 1 it is zero, and
    only self-loops (bumps) start planning.

    Args:
        n_states, n_actions, rng, alpha, gamma, q0: as `TabularLearner`'s.
        delta: δ, the priority a pair needs to be queued.
        planning_steps: model updates after each real step, at most.
    """

    name = "dyna"

    def __init__(
        self,
        n_states: int,
        n_actions: int,
        rng: np.random.Generator,
        *,
        alpha: float = 0.5,
        gamma: float = 0.95,
        q0: float = 0.0,
        delta: float = 10.0,
        planning_steps: int = 10,
    ) -> None:
        super().__init__(n_states, n_actions, rng, alpha=alpha, gamma=gamma, q0=q0)
        if delta < 0:
            raise ValueError(f"delta {delta} is negative (allowed: >= 0)")
        if planning_steps < 0:
            raise ValueError(f"planning_steps {planning_steps} is negative (allowed: >= 0)")
        self.delta = float(delta)
        self.planning_steps = int(planning_steps)
        self.model: dict[Pair, tuple[int, float, bool]] = {}
        self.predecessors: dict[int, dict[Pair, None]] = {}
        self.queue: list[tuple[float, int, int, int]] = []
        self.queued: dict[Pair, float] = {}
        self._counter = 0
        self.planning_updates = 0

    # The TD target r + γV(y) is written out here, in _q_update and in update rather than
    # called: planning computes it for every predecessor of every popped pair, and one shared
    # method made `dyna` and `env-dyna` twice as slow (bench.learners: 2.9 -> 5.5 µs a step).
    def _priority(self, pair: Pair) -> float:
        nxt, reward, terminated = self.model[pair]
        target = reward if terminated else reward + self.gamma * max(self.q[nxt])
        return abs(target - self.q[pair[0]][pair[1]])

    def _push(self, pair: Pair, priority: float) -> None:
        if priority < self.delta or self.queued.get(pair, -1.0) >= priority:
            return
        self.queued[pair] = priority
        self._counter += 1
        heapq.heappush(self.queue, (-priority, self._counter, pair[0], pair[1]))

    def _pop(self) -> Pair | None:
        while self.queue:
            neg_priority, _, s, a = heapq.heappop(self.queue)
            if self.queued.get((s, a)) == -neg_priority:
                del self.queued[(s, a)]
                return (s, a)
        return None

    def _q_update(self, pair: Pair) -> None:
        nxt, reward, terminated = self.model[pair]
        row = self.q[pair[0]]
        target = reward if terminated else reward + self.gamma * max(self.q[nxt])
        row[pair[1]] += self.alpha * (target - row[pair[1]])

    def update(
        self,
        state: int,
        action: int,
        reward: float,
        next_state: int,
        terminated: bool,
        info: Info | None = None,
    ) -> None:
        """Direct update, model, predecessor, queue; then up to n planning updates."""
        pair = (state, action)
        self.model[pair] = (next_state, float(reward), bool(terminated))
        q, row = self.q, self.q[state]
        target = reward if terminated else reward + self.gamma * max(q[next_state])
        row[action] += self.alpha * (target - row[action])
        if next_state == state and not terminated:  # the update moved V(s') too
            target = reward + self.gamma * max(row)
        preds = self.predecessors.get(next_state)
        if preds is None:
            preds = self.predecessors[next_state] = {}
        preds[pair] = None
        priority = abs(target - row[action])
        if priority >= self.delta:
            self._push(pair, priority)
        if not self.queue:
            return
        for _ in range(self.planning_steps):
            popped = self._pop()
            if popped is None:
                break
            self._q_update(popped)
            self.planning_updates += 1
            for before in self.predecessors.get(popped[0], {}):
                self._push(before, self._priority(before))

    def state_parts(self) -> tuple[str, ...]:
        """The Q table and the model."""
        return (*super().state_parts(), "model")

    def state_dict(self) -> dict[str, Any]:
        """Q, random stream, model, predecessors and the queue."""
        return {
            **super().state_dict(),
            "model": [[s, a, n, r, t] for (s, a), (n, r, t) in self.model.items()],
            "predecessors": [[y, [list(p) for p in ps]] for y, ps in self.predecessors.items()],
            "queue": [list(entry) for entry in self.queue],
            "queued": [[s, a, p] for (s, a), p in self.queued.items()],
            "counter": self._counter,
            "planning_updates": self.planning_updates,
        }

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore everything from `state_dict()`."""
        super().load_state_dict(state)
        self.model = {
            (int(s), int(a)): (int(n), float(r), bool(t)) for s, a, n, r, t in state["model"]
        }
        self.predecessors = {
            int(y): {(int(s), int(a)): None for s, a in ps} for y, ps in state["predecessors"]
        }
        self.queue = [(float(p), int(c), int(s), int(a)) for p, c, s, a in state["queue"]]
        self.queued = {(int(s), int(a)): float(p) for s, a, p in state["queued"]}
        self._counter = int(state["counter"])
        self.planning_updates = int(state["planning_updates"])
