"""Named parameter sets for the learners: the paper's, and a tuned one that beats it."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from learners.registry import LEARNERS
from mazelab.errors import ConfigError

PAPER_RESULTS: dict[str, dict[str, int]] = {
    "q": {"final_path": 28, "total_steps": 80156},
    "q-lambda": {"final_path": 30, "total_steps": 48571},
    "fast-q-lambda": {"final_path": 30, "total_steps": 50684},
    "dyna": {"final_path": 27, "total_steps": 34145},
    "env-q": {"final_path": 28, "total_steps": 45368},
}
"""The paper's single runs (§4.1, dyna-18x12, 1000 trials)."""
PAPER_SETTING = ("dyna-18x12", 1000)
"""The maze and number of trials of those runs: only there are they comparable."""


def paper_comparable(maze_name: str, trials: int) -> bool:
    """Whether a run on `maze_name` with `trials` trials can stand beside the paper's runs."""
    return (maze_name, trials) == PAPER_SETTING


@dataclass(frozen=True)
class Preset:
    """An ε schedule and per-learner parameters (applied where a learner takes them)."""

    name: str
    description: str
    epsilon: Mapping[str, float] = field(
        default_factory=lambda: {"start": 0.9, "step": 0.05, "floor": 0.1}
    )
    common: Mapping[str, Any] = field(default_factory=dict)
    per_learner: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)

    def params_for(
        self, learner: str, overrides: Mapping[str, Any] | None = None
    ) -> dict[str, Any]:
        """The parameters of `learner` under this preset, then `overrides`, where accepted."""
        accepted = LEARNERS[learner].parameters()
        merged = {**self.common, **self.per_learner.get(learner, {}), **(overrides or {})}
        return {k: v for k, v in merged.items() if k in accepted}

    def epsilon_for(
        self, learner: str, overrides: Mapping[str, Any] | None = None
    ) -> dict[str, float]:
        """The ε schedule (start, step, floor) of `learner`: preset, per-learner, overrides."""
        eps = dict(self.epsilon)
        for source in (self.per_learner.get(learner, {}), overrides or {}):
            for key in ("start", "step", "floor"):
                if f"epsilon_{key}" in source:
                    eps[key] = float(source[f"epsilon_{key}"])
        return eps


_PAPER_EPSILON = {"epsilon_start": 0.9, "epsilon_step": 0.05, "epsilon_floor": 0.1}

PRESETS: dict[str, Preset] = {
    "paper": Preset(
        "paper",
        "the paper's parameters: α 0.5, γ 0.95, λ 0.9, trace threshold 1e-4, δ 10, n 10, "
        "ε 0.9 − 0.05 per found path, floor 0.1",
    ),
    "tuned": Preset(
        "tuned",
        "optimism or exact backups in place of undirected exploration: Q0 = 100 with ε "
        "0.5 − 0.05 per found path down to 0.01 for Q, the Q(λ)s (replacing traces, λ 0.5) "
        "and DYNA (δ 1); α 1 (exact in a deterministic maze) for Q with environmental "
        "information; δ 1 with 50 planning steps for DYNA with environmental information, "
        "both on the paper's ε schedule",
        epsilon={"start": 0.5, "step": 0.05, "floor": 0.01},
        common={"q0": 100.0},
        per_learner={
            "q-lambda": {"traces": "replacing", "lam": 0.5},
            "watkins-q-lambda": {"traces": "replacing", "lam": 0.5},
            "fast-q-lambda": {"traces": "replacing", "lam": 0.5},
            "dyna": {"delta": 1.0},
            "env-q": {"q0": 0.0, "alpha": 1.0, **_PAPER_EPSILON},
            "env-dyna": {"q0": 0.0, "delta": 1.0, "planning_steps": 50, **_PAPER_EPSILON},
        },
    ),
}


PRESETS["lab"] = Preset(
    "lab",
    "for robot runs of 25 trials, where ε = 0.9 would mean thousands of random moves a trial "
    "(hours at 300 baud): optimistic initial values (Q0 = 100) do the exploring, greedily "
    "(ε = 0), with α = 1 since a cell move is deterministic; the paper gives no lab parameters. "
    "DYNA with environmental information keeps α = 0.5: DYNA queues a real step by the error "
    "left after its direct update, which α = 1 makes zero, and the mask leaves no bumps to "
    "plan from, so with α = 1 it would never plan",
    epsilon={"start": 0.0, "step": 0.0, "floor": 0.0},
    common={"alpha": 1.0, "q0": 100.0},
    per_learner={
        "q-lambda": {"traces": "replacing", "lam": 0.5},
        "watkins-q-lambda": {"traces": "replacing", "lam": 0.5},
        "fast-q-lambda": {"traces": "replacing", "lam": 0.5},
        "dyna": {"delta": 1.0},
        "env-q": {"q0": 0.0, **_PAPER_EPSILON},
        "env-dyna": {
            "q0": 0.0,
            "alpha": 0.5,
            "delta": 1.0,
            "planning_steps": 50,
            **_PAPER_EPSILON,
        },
    },
)


def get_preset(name: str) -> Preset:
    """A preset by name, or a ConfigError listing the presets."""
    try:
        return PRESETS[name]
    except KeyError:
        raise ConfigError(
            "preset", f"unknown preset {name!r}", allowed=", ".join(PRESETS)
        ) from None
