"""The interface loop's own state: where the learner thinks the robot is, what it has learned
of the maze, the counters; JSON-ready for checkpoints."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from mazelab.directions import Cell
from mazelab.interface.phases import PhaseTimes
from mazelab.state_keys import by_name

COUNTERS = (
    "corrections",
    "bumps",
    "blocked",
    "touches",
    "timeouts",
    "return_moves",
    "gave_up",
    "recentres",
    "interventions",
)  # 0.10.0's checkpoints list these, in this order
ADDED_COUNTERS = ("timeouts_arrived", "aligns", "aligns_since_moved")  # since 0.21.0, 0.26.0


@dataclass
class LoopState:
    """Everything the loop carries from step to step."""

    cell: Cell
    trial: int = 0
    steps_in_trial: int = 0
    total_actions: int = 0
    actions_per_trial: list[int] = field(default_factory=list)
    known_free: set[Cell] = field(default_factory=set)
    known_blocked: dict[Cell, set[int]] = field(default_factory=dict)
    corrections: int = 0
    bumps: int = 0
    blocked: int = 0
    touches: int = 0
    timeouts: int = 0
    timeouts_arrived: int = 0  # ... of them in the cell the MOVE was sent to: moves made
    return_moves: int = 0
    gave_up: int = 0
    recentres: int = 0
    interventions: int = 0
    aligns: int = 0  # ALIGNs: the robot squared itself on the grid
    aligns_since_moved: int = 0
    heading_offset: int = 0  # quarter turns the robot's real heading is ahead of its belief
    heading_fixes: int = 0
    # the last MOVED: from cell, physical direction, its start's offset (cells E, S) there
    pending_move: tuple[Cell, int, tuple[float, float]] | None = None
    refusals_in_a_row: int = 0  # moves refused toward cells stood in, since the last MOVED
    phases: PhaseTimes = field(default_factory=PhaseTimes)  # where the time went

    def state_dict(self) -> dict[str, Any]:
        """JSON-ready copy."""
        return {
            "cell": list(self.cell),
            "trial": self.trial,
            "steps_in_trial": self.steps_in_trial,
            "total_actions": self.total_actions,
            "actions_per_trial": list(self.actions_per_trial),
            "known_free": sorted([list(c) for c in self.known_free]),
            "known_blocked": [[list(c), sorted(d)] for c, d in sorted(self.known_blocked.items())],
            "counters": {name: getattr(self, name) for name in COUNTERS + ADDED_COUNTERS},
            "heading_offset": self.heading_offset,
            "heading_fixes": self.heading_fixes,
            "refusals_in_a_row": self.refusals_in_a_row,
            "pending_move": None
            if self.pending_move is None
            else {
                "cell": list(self.pending_move[0]),
                "direction": self.pending_move[1],
                "offset": list(self.pending_move[2]),
            },
            **self.phases.state_dict(),
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> LoopState:
        """Inverse of `state_dict` (also 0.10.0's, with the counters, the heading and the
        pending move as lists)."""
        state = cls(cell=(int(data["cell"][0]), int(data["cell"][1])))
        state.trial = int(data["trial"])
        state.steps_in_trial = int(data["steps_in_trial"])
        state.total_actions = int(data["total_actions"])
        state.actions_per_trial = [int(v) for v in data["actions_per_trial"]]
        state.known_free = {(int(r), int(c)) for r, c in data["known_free"]}
        state.known_blocked = {
            (int(c[0]), int(c[1])): {int(d) for d in ds} for c, ds in data["known_blocked"]
        }
        counters = by_name(data["counters"], COUNTERS)
        for name in COUNTERS:
            setattr(state, name, int(counters[name]))
        for name in ADDED_COUNTERS:
            setattr(state, name, int(counters.get(name, 0)))
        offset, fixes = data["heading"] if "heading" in data else (
            data["heading_offset"], data["heading_fixes"]
        )  # fmt: skip
        state.heading_offset, state.heading_fixes = int(offset), int(fixes)
        state.refusals_in_a_row = int(data.get("refusals_in_a_row", 0))  # (before 0.17.0: 0)
        pending = data["pending_move"]
        if pending is not None:  # (before 0.17.0 kept only from a start near the centre)
            pending = {"offset": (0.0, 0.0), **by_name(pending, ("cell", "direction"))}
            cell, (dx, dy) = pending["cell"], pending["offset"]
            start = (int(cell[0]), int(cell[1]))
            state.pending_move = (start, int(pending["direction"]), (float(dx), float(dy)))
        state.phases = PhaseTimes.from_dict(data)
        return state
