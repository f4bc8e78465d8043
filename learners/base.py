"""The common interface of the tabular learners: ε-greedy with random ties, update, state."""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from typing import Any, ClassVar, Protocol

import numpy as np

from learners.random_stream import RandomStream

Mask = Sequence[bool] | Sequence[int] | np.ndarray
Info = Mapping[str, Any]


class TabularLearner(ABC):
    """A Q table over `n_states` × `n_actions` with ε-greedy action choice.

    Ties in the argmax are broken at random (a first-index argmax makes an agent with Q = 0
    bump the same wall again and again). `mask[a]` truthy allows action a; the mask only
    shapes the behaviour policy, never the update targets.

    Args:
        n_states, n_actions: the table's size (states are cells, actions the four ways).
        rng: the random stream of exploration and of ties.
        alpha, gamma, q0: step size (0 < α ≤ 1), discount (0 ≤ γ ≤ 1), initial Q value.
    """

    name: ClassVar[str] = "tabular"
    uses_environment_info: ClassVar[bool] = False

    def __init__(
        self,
        n_states: int,
        n_actions: int,
        rng: np.random.Generator,
        *,
        alpha: float = 0.5,
        gamma: float = 0.95,
        q0: float = 0.0,
    ) -> None:
        if n_states < 1 or n_actions < 1:
            raise ValueError(f"need at least one state and action, got {n_states}, {n_actions}")
        if not 0.0 < alpha <= 1.0:
            raise ValueError(f"alpha {alpha} is out of range (allowed: 0 < alpha <= 1)")
        if not 0.0 <= gamma <= 1.0:
            raise ValueError(f"gamma {gamma} is out of range (allowed: 0 to 1)")
        self.n_states = n_states
        self.n_actions = n_actions
        self.alpha = float(alpha)
        self.gamma = float(gamma)
        self.q0 = float(q0)
        self.random = RandomStream(rng)
        self.q: list[list[float]] = [[self.q0] * n_actions for _ in range(n_states)]

    # -- reading Q ---------------------------------------------------------------------
    def row(self, state: int) -> list[float]:
        """The up-to-date Q values of one state (lazy learners settle them first)."""
        return self.q[state]

    def value(self, state: int) -> float:
        """V(s) = max_a Q(s, a)."""
        return max(self.row(state))

    def q_table(self) -> np.ndarray:
        """The whole Q table as an (n_states, n_actions) array (a copy)."""
        return np.array([self.row(s) for s in range(self.n_states)], dtype=np.float64)

    # -- acting ------------------------------------------------------------------------
    def act(
        self, state: int, epsilon: float, mask: Mask | None = None, info: Info | None = None
    ) -> int:
        """ε-greedy action among the allowed ones; random among tied maxima."""
        if mask is not None:
            return self.act_among(state, epsilon, [a for a in range(self.n_actions) if mask[a]])
        row = self.row(state)
        random = self.random
        if random.uniform() < epsilon:
            return random.below(self.n_actions)
        best = max(row)
        if row.count(best) == 1:
            return row.index(best)
        ties = [a for a, value in enumerate(row) if value == best]
        return ties[random.below(len(ties))]

    def act_among(self, state: int, epsilon: float, allowed: Sequence[int]) -> int:
        """ε-greedy among the `allowed` action indices; random among tied maxima."""
        if not allowed:
            raise ValueError(f"the mask allows no action in state {state}")
        row = self.row(state)
        random = self.random
        if random.uniform() < epsilon:
            return allowed[random.below(len(allowed))]
        if len(allowed) == 1:
            return allowed[0]
        best = max([row[a] for a in allowed])
        ties = [a for a in allowed if row[a] == best]
        if len(ties) == 1:
            return ties[0]
        return ties[random.below(len(ties))]

    def greedy_action(self, state: int, mask: Mask | None = None) -> int:
        """The greedy action (random among ties), without exploration."""
        return self.act(state, 0.0, mask)

    # -- learning ----------------------------------------------------------------------
    def begin_trial(self, state: int, info: Info | None = None) -> None:  # noqa: B027 (hook)
        """Called when an attempt starts at `state` (after a reset)."""

    @abstractmethod
    def update(
        self,
        state: int,
        action: int,
        reward: float,
        next_state: int,
        terminated: bool,
        info: Info | None = None,
    ) -> None:
        """Learn from one transition (s, a, r, s', terminated)."""

    def end_trial(self) -> None:  # noqa: B027 (optional hook)
        """Called when an attempt ends (goal, restart or step cap); clears per-trial state."""

    def gives_up(self) -> bool:
        """Whether the learner asks to abandon the current attempt (dead-end restart)."""
        return False

    # -- checkpoints -------------------------------------------------------------------
    def state_parts(self) -> tuple[str, ...]:
        """What its state holds, as a warm start reports it carried over."""
        return ("Q table",)

    def forget_layout(self) -> tuple[str, ...]:
        """Drop what holds only for the obstacles it was learned among (a warm start on a
        maze whose obstacles moved); returns the parts dropped."""
        return ()

    def state_dict(self) -> dict[str, Any]:
        """JSON-ready state: enough to continue exactly where this learner is."""
        return {
            "name": self.name,
            "q": [list(r) for r in self.q],
            "random": self.random.state_dict(),
        }

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore from `state_dict()` of a learner built with the same parameters."""
        if state["name"] != self.name:
            raise ValueError(f"checkpoint is for learner {state['name']!r}, not {self.name!r}")
        q = state["q"]
        if len(q) != self.n_states or any(len(r) != self.n_actions for r in q):
            raise ValueError("checkpoint Q table has the wrong shape")
        self.q = [[float(v) for v in r] for r in q]
        self.random.load_state_dict(state["random"])

    def target(self, reward: float, next_state: int, terminated: bool) -> float:
        """r + γ V(s'), with V(terminal) = 0."""
        if terminated:
            return reward
        return reward + self.gamma * self.value(next_state)


class Learner(Protocol):
    """What a training loop needs of a learner: the TabularLearner interface."""

    @property
    def name(self) -> str:
        """Registry name."""

    @property
    def uses_environment_info(self) -> bool:
        """Whether it masks its behaviour with environmental information."""

    @property
    def n_states(self) -> int:
        """Number of states."""

    @property
    def n_actions(self) -> int:
        """Number of actions."""

    def act(
        self, state: int, epsilon: float, mask: Mask | None = None, info: Info | None = None
    ) -> int:
        """ε-greedy action."""

    def greedy_action(self, state: int, mask: Mask | None = None) -> int:
        """Greedy action, random among ties."""

    def row(self, state: int) -> list[float]:
        """Up-to-date Q values of a state."""

    def value(self, state: int) -> float:
        """V(s)."""

    def q_table(self) -> np.ndarray:
        """The Q table as an array."""

    def begin_trial(self, state: int, info: Info | None = None) -> None:
        """An attempt starts."""

    def update(
        self,
        state: int,
        action: int,
        reward: float,
        next_state: int,
        terminated: bool,
        info: Info | None = None,
    ) -> None:
        """Learn from one transition."""

    def end_trial(self) -> None:
        """An attempt ends."""

    def gives_up(self) -> bool:
        """Whether to abandon the attempt."""

    def state_parts(self) -> tuple[str, ...]:
        """What its state holds (the Q table, a model, a bump memory)."""

    def forget_layout(self) -> tuple[str, ...]:
        """Drop what holds only for one obstacle layout; the parts dropped."""

    def state_dict(self) -> dict[str, Any]:
        """JSON-ready state."""

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore state."""
