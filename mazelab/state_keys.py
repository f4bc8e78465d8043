"""Checkpoints name their fields; 0.10.0 and earlier wrote some parts as positional lists.
`by_name` reads either, so each `load_state_dict` says its field order once."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any


def by_name(data: Mapping[str, Any] | Sequence[Any], names: Sequence[str]) -> Mapping[str, Any]:
    """`data` as a mapping: one already is; a list (0.10.0's layout) is matched to `names`."""
    if isinstance(data, Mapping):
        return data
    return dict(zip(names, data, strict=True))
