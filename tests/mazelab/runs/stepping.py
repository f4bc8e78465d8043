"""One learning step of a run whose learner is told which way to go: the arguments the
learner's update was given (shared by the tests of replies and time-outs)."""

from __future__ import annotations

from typing import Any

import pytest

from mazelab.directions import Direction
from mazelab.runs.run import Run


def step_toward(run: Run, move: Direction, patch: pytest.MonkeyPatch) -> tuple[Any, ...]:
    """One `run.loop.step()` whose learner picks `move`; its update's arguments (state,
    action, reward, next state, terminated, info)."""
    updates: list[tuple[Any, ...]] = []
    learner_update = run.learner.update

    def update(*args: Any) -> None:
        updates.append(args)
        learner_update(*args)

    patch.setattr(run.learner, "act", lambda *_: int(move))
    patch.setattr(run.learner, "update", update)
    run.loop.step()
    assert len(updates) == 1, f"one step should update the learner once, not {len(updates)}"
    return updates[0]
