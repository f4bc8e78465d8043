"""Eligibility-trace kinds shared by the Q(λ) learners."""

from __future__ import annotations

from typing import Literal, get_args

TraceKind = Literal["accumulating", "replacing"]
TRACE_KINDS: tuple[TraceKind, ...] = get_args(TraceKind)


def check_trace_kind(kind: str) -> TraceKind:
    """Return `kind` if it names a trace kind, else raise ValueError listing the kinds."""
    if kind not in TRACE_KINDS:
        raise ValueError(f"traces {kind!r} is unknown (allowed: {', '.join(TRACE_KINDS)})")
    return kind


def check_lambda(lam: float) -> float:
    """Return λ if it lies in [0, 1], else raise ValueError."""
    if not 0.0 <= lam <= 1.0:
        raise ValueError(f"lam {lam} is out of range (allowed: 0 to 1)")
    return float(lam)


def pairs_to_json(traces: dict[tuple[int, int], float]) -> list[list[float]]:
    """A trace dict as [[state, action, value], ...] in insertion order."""
    return [[s, a, v] for (s, a), v in traces.items()]


def pairs_from_json(items: list[list[float]]) -> dict[tuple[int, int], float]:
    """The inverse of `pairs_to_json`."""
    return {(int(s), int(a)): float(v) for s, a, v in items}
