"""One-step Q-learning."""

from __future__ import annotations

from learners.base import Info, TabularLearner


class QLearning(TabularLearner):
    """Q(s,a) ← Q(s,a) + α (r + γ V(s') − Q(s,a))."""

    name = "q"

    def update(
        self,
        state: int,
        action: int,
        reward: float,
        next_state: int,
        terminated: bool,
        info: Info | None = None,
    ) -> None:
        """Move Q(s, a) a fraction α toward the one-step target."""
        row = self.q[state]
        target = reward if terminated else reward + self.gamma * max(self.q[next_state])
        row[action] += self.alpha * (target - row[action])
