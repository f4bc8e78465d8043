"""Environmental information (paper §3.1) as a wrapper that works over any learner."""

from __future__ import annotations

from collections.abc import Container, Mapping, Sequence
from typing import Any, Literal, get_args

import numpy as np

from learners.base import Info, Mask, TabularLearner

DeadEndPolicy = Literal["backtrack", "restart"]
_NOTHING: frozenset[int] = frozenset()
DEAD_END_POLICIES: tuple[DeadEndPolicy, ...] = get_args(DeadEndPolicy)


class EnvironmentalInformation:
    """Wraps a learner with what the robot knows of its surroundings.

    1. A bump costs `bump_penalty` (the reward becomes r − penalty) and the blocked action is
       remembered, so it is not tried again.
    2. No immediate step back to the cell just left.
    3. No cell is entered twice in a trial. When every other neighbour is blocked or visited
       (a dead end), `restart` gives up the attempt (`gives_up()` turns true) and
       `backtrack` steps back along the trial's path and continues; back where the path
       began, it forgets the cells visited and sweeps again from there (on the grid the
       goal comes first; a real robot's faults can hide it from a sweep).
    Only the behaviour policy is masked; the inner learner's targets use every action.
    The env's `info` supplies `blocked` (which actions a sensor sees blocked, optional),
    `next_states` (the state each action leads to, required) and `bumped`.
    `max_steps_per_trial` caps an attempt (it then gives up too).

    Args:
        inner: the learner that chooses among the moves left and learns from each result.
        bump_penalty: subtracted from a bump's reward (rule 1).
        no_back_step: rule 2 on or off.
        no_revisit: rule 3 on or off.
        dead_end: at a dead end, "restart" (give the attempt up) or "backtrack".
        max_steps_per_trial: steps after which an attempt gives up (None: no cap).
    """

    uses_environment_info = True

    def __init__(
        self,
        inner: TabularLearner,
        *,
        bump_penalty: float = 100.0,
        no_back_step: bool = True,
        no_revisit: bool = True,
        dead_end: str = "backtrack",
        max_steps_per_trial: int | None = None,
    ) -> None:
        if dead_end not in DEAD_END_POLICIES:
            raise ValueError(
                f"dead_end {dead_end!r} is unknown (allowed: {', '.join(DEAD_END_POLICIES)})"
            )
        if max_steps_per_trial is not None and max_steps_per_trial < 1:
            raise ValueError(f"max_steps_per_trial {max_steps_per_trial} (allowed: >= 1 or None)")
        self.inner = inner
        self.name = f"env-{inner.name}"
        self.bump_penalty = float(bump_penalty)
        self.no_back_step = no_back_step
        self.no_revisit = no_revisit
        self.dead_end: DeadEndPolicy = dead_end
        self.max_steps_per_trial = max_steps_per_trial
        self.known_blocked: dict[int, set[int]] = {}
        self._none_blocked = (False,) * inner.n_actions
        self._actions = range(inner.n_actions)
        self._visited: set[int] = set()
        self._path: list[int] = []
        self._previous: int | None = None
        self._steps = 0
        self._give_up = False
        self.restarts = 0
        self.backtracks = 0

    # -- the learner interface, delegated ----------------------------------------------
    @property
    def n_states(self) -> int:
        """Number of states of the inner learner."""
        return self.inner.n_states

    @property
    def n_actions(self) -> int:
        """Number of actions of the inner learner."""
        return self.inner.n_actions

    def row(self, state: int) -> list[float]:
        """The inner learner's Q row."""
        return self.inner.row(state)

    def value(self, state: int) -> float:
        """The inner learner's V(s)."""
        return self.inner.value(state)

    def q_table(self) -> np.ndarray:
        """The inner learner's Q table."""
        return self.inner.q_table()

    def greedy_action(self, state: int, mask: Mask | None = None) -> int:
        """The inner learner's greedy action."""
        return self.inner.greedy_action(state, mask)

    # -- the environmental information -------------------------------------------------
    def allowed_actions(self, state: int, info: Info) -> list[int]:
        """Actions not blocked, not stepping straight back and not entering a visited cell."""
        next_states = _next_states(info)
        blocked = info.get("blocked") or self._none_blocked
        remembered = self.known_blocked.get(state, _NOTHING)
        excluded: Container[int | None]
        if self.no_revisit:  # the visited cells include this one and the previous one
            excluded = self._visited
        elif self.no_back_step:
            excluded = {state, self._previous}
        else:
            excluded = {state}
        return [
            a
            for a in self._actions
            if not blocked[a] and next_states[a] not in excluded and a not in remembered
        ]

    def begin_trial(self, state: int, info: Info | None = None) -> None:
        """A fresh attempt from `state`: nothing visited but it."""
        self._visited = {state}
        self._path = []
        self._previous = None
        self._steps = 0
        self._give_up = False
        self.inner.begin_trial(state, info)
        if info is not None:
            self._check_dead_end(state, info)

    def act(
        self, state: int, epsilon: float, mask: Mask | None = None, info: Info | None = None
    ) -> int:
        """ε-greedy among the allowed actions; at a dead end, the step back (backtrack)."""
        if info is None:
            raise ValueError("environmental information needs the env's info (next_states)")
        allowed = self.allowed_actions(state, info)
        if mask is not None:
            allowed = [a for a in allowed if mask[a]]
        if not allowed:
            allowed = self._fallback(state, info)
        return self.inner.act_among(state, epsilon, allowed)

    def _fallback(self, state: int, info: Info) -> list[int]:
        next_states = _next_states(info)
        if self._path:
            back = self._path[-1]
            toward = [a for a in range(self.n_actions) if int(next_states[a]) == back]
            if toward:
                self.backtracks += 1
                return toward
        else:  # back where the attempt's path began, every way visited: sweep again
            self._visited = {state}
            allowed = self.allowed_actions(state, info)
            if allowed:
                return allowed
        blocked = info.get("blocked")
        remembered = self.known_blocked.get(state, ())
        free = [
            a
            for a in range(self.n_actions)
            if not (blocked is not None and blocked[a]) and a not in remembered
        ]
        return free or list(range(self.n_actions))

    def update(
        self,
        state: int,
        action: int,
        reward: float,
        next_state: int,
        terminated: bool,
        info: Info | None = None,
    ) -> None:
        """Penalise bumps, learn through the inner learner, track the trial's path."""
        bumped = bool(info.get("bumped", next_state == state)) if info else next_state == state
        if bumped:
            reward -= self.bump_penalty
            self.known_blocked.setdefault(state, set()).add(action)
        self.inner.update(state, action, reward, next_state, terminated, info)
        self._steps += 1
        if not bumped and next_state != state:  # it moved (a stay, a time-out say, is no move)
            path = self._path
            if path and next_state == path[-1]:
                path.pop()
            else:
                path.append(state)
            self._previous = state
            self._visited.add(next_state)
        if terminated:
            return
        cap = self.max_steps_per_trial
        if cap is not None and self._steps >= cap:
            self._give_up = True
        elif self.dead_end == "restart" and info is not None:
            self._check_dead_end(next_state, info)

    def _check_dead_end(self, state: int, info: Info) -> None:
        if self.dead_end == "restart" and not self.allowed_actions(state, info):
            self._give_up = True

    def gives_up(self) -> bool:
        """True when the attempt should be abandoned (dead end with `restart`, or step cap)."""
        return self._give_up

    def end_trial(self) -> None:
        """End the attempt for the inner learner too."""
        if self._give_up:
            self.restarts += 1
        self._give_up = False
        self.inner.end_trial()

    # -- checkpoints -------------------------------------------------------------------
    def state_parts(self) -> tuple[str, ...]:
        """The inner learner's parts and the bump memory."""
        return (*self.inner.state_parts(), "bump memory")

    def forget_layout(self) -> tuple[str, ...]:
        """Forget the remembered bumps: they were made among other obstacles."""
        self.known_blocked = {}
        return ("bump memory",)

    def state_dict(self) -> dict[str, Any]:
        """The inner learner's state plus the trial's path, visits and remembered bumps."""
        return {
            "name": self.name,
            "inner": self.inner.state_dict(),
            "known_blocked": [[s, sorted(a)] for s, a in self.known_blocked.items()],
            "visited": sorted(self._visited),
            "path": list(self._path),
            "previous": self._previous,
            "steps": self._steps,
            "give_up": self._give_up,
            "restarts": self.restarts,
            "backtracks": self.backtracks,
        }

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore from `state_dict()`."""
        if state["name"] != self.name:
            raise ValueError(f"checkpoint is for learner {state['name']!r}, not {self.name!r}")
        self.inner.load_state_dict(state["inner"])
        self.known_blocked = {int(s): {int(a) for a in acts} for s, acts in state["known_blocked"]}
        self._visited = {int(s) for s in state["visited"]}
        self._path = [int(s) for s in state["path"]]
        self._previous = None if state["previous"] is None else int(state["previous"])
        self._steps = int(state["steps"])
        self._give_up = bool(state["give_up"])
        self.restarts = int(state["restarts"])
        self.backtracks = int(state["backtracks"])


def _next_states(info: Info) -> Sequence[int]:
    try:
        return info["next_states"]  # type: ignore[no-any-return]
    except KeyError:
        raise ValueError(
            "environmental information needs info['next_states'] from the env"
        ) from None
