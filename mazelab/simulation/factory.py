"""Build a registered learner and its ε schedule, turning bad names and parameters into
ConfigError."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from learners.base import Learner
from learners.registry import UnknownLearnerError, make_learner
from learners.schedule import EpsilonSchedule
from mazelab.errors import ConfigError


def build_learner(
    name: str,
    n_states: int,
    n_actions: int,
    rng: np.random.Generator,
    params: Mapping[str, Any] | None = None,
) -> Learner:
    """`learners.make_learner`, with one-line ConfigErrors naming the learner field."""
    try:
        return make_learner(name, n_states, n_actions, rng, params)
    except UnknownLearnerError as exc:
        raise ConfigError("learner", str(exc)) from None
    except (TypeError, ValueError) as exc:
        raise ConfigError("learner parameters", f"{name}: {exc}") from None


def build_schedule(epsilon: Mapping[str, float]) -> EpsilonSchedule:
    """An ε schedule from its `start`, `step` and `floor`, with a one-line ConfigError naming
    the epsilon field when one is out of range."""
    try:
        return EpsilonSchedule(epsilon["start"], epsilon["step"], epsilon["floor"])
    except ValueError as exc:
        raise ConfigError("epsilon", str(exc)) from None
