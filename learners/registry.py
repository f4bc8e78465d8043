"""Learners by name, with the paper's parameters as defaults."""

from __future__ import annotations

import inspect
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from learners.base import Learner, TabularLearner
from learners.dyna import Dyna
from learners.environmental import EnvironmentalInformation
from learners.fast_q_lambda import FastQLambda
from learners.peng_q_lambda import PengQLambda
from learners.q_learning import QLearning
from learners.watkins_q_lambda import WatkinsQLambda

_ENV_PARAMS = ("bump_penalty", "no_back_step", "no_revisit", "dead_end", "max_steps_per_trial")


class UnknownLearnerError(ValueError):
    """A learner name or parameter that the registry does not know."""


@dataclass(frozen=True)
class LearnerSpec:
    """How to build one registered learner."""

    name: str
    inner: type[TabularLearner]
    environmental: bool
    summary: str

    def parameters(self) -> dict[str, Any]:
        """Every parameter this learner takes, with its default."""
        params = _defaults(self.inner)
        if self.environmental:
            params.update(_defaults(EnvironmentalInformation, skip=("inner",)))
        return params


LEARNERS: dict[str, LearnerSpec] = {
    spec.name: spec
    for spec in (
        LearnerSpec("q", QLearning, False, "one-step Q-learning"),
        LearnerSpec("q-lambda", PengQLambda, False, "Peng & Williams online Q(λ)"),
        LearnerSpec("watkins-q-lambda", WatkinsQLambda, False, "Watkins's Q(λ)"),
        LearnerSpec("fast-q-lambda", FastQLambda, False, "fast online Q(λ), Wiering & Schmidhuber"),
        LearnerSpec("dyna", Dyna, False, "DYNA with a priority queue"),
        LearnerSpec("env-q", QLearning, True, "Q-learning with environmental information"),
        LearnerSpec("env-dyna", Dyna, True, "DYNA with environmental information"),
    )
}


def learner_names() -> list[str]:
    """All registered names, in the paper's order."""
    return list(LEARNERS)


def make_learner(
    name: str,
    n_states: int,
    n_actions: int,
    rng: np.random.Generator,
    params: Mapping[str, Any] | None = None,
) -> Learner:
    """Build a learner by name; `params` override the paper's defaults.

    Raises UnknownLearnerError naming the allowed names or parameters.
    """
    spec = LEARNERS.get(name)
    if spec is None:
        raise UnknownLearnerError(f"unknown learner {name!r} (allowed: {', '.join(LEARNERS)})")
    params = dict(params or {})
    allowed = spec.parameters()
    unknown = sorted(set(params) - set(allowed))
    if unknown:
        raise UnknownLearnerError(
            f"learner {name!r} takes no parameter {unknown[0]!r} (allowed: {', '.join(allowed)})"
        )
    env_params = {k: params.pop(k) for k in _ENV_PARAMS if k in params}
    inner = spec.inner(n_states, n_actions, rng, **params)
    if not spec.environmental:
        return inner
    return EnvironmentalInformation(inner, **env_params)


def _defaults(target: Callable[..., Any], skip: tuple[str, ...] = ()) -> dict[str, Any]:
    skipped = {"self", "n_states", "n_actions", "rng", *skip}
    return {
        p.name: p.default
        for p in inspect.signature(target).parameters.values()
        if p.name not in skipped and p.kind is inspect.Parameter.KEYWORD_ONLY
    }
