"""One MOVE's accuracy on the twin, against its true pose: the squaring on the tape takes
out most of the timed turn's heading error, and a noise-free move ends within a few
millimetres of the next centre's line (a corridor leaves 19 mm each side)."""

from __future__ import annotations

import numpy as np
import pytest

from twin.move_accuracy import move_errors, summary_line
from twin.world import TwinConfig


@pytest.mark.slow
def test_a_noise_free_move_ends_near_the_next_centre_squared_on_the_tape() -> None:
    errors = move_errors(TwinConfig(noise_scale=0.0), moves=30, seed=1)
    assert len(errors) >= 25, f"most moves toward a free neighbour end MOVED: {len(errors)}"
    turn = np.abs([e.turn_deg for e in errors])
    squared = np.abs([e.squared_deg for e in errors])
    lateral = np.abs([e.lateral_mm for e in errors])
    assert squared.mean() < 0.5 * turn.mean(), (
        f"squaring should halve the error: {summary_line(errors)}"
    )
    assert lateral.max() < 6.0, f"a noise-free move ends off the line: {summary_line(errors)}"
    assert np.abs([e.final_deg for e in errors]).max() < 2.5, summary_line(errors)
    assert np.abs([e.along_mm for e in errors]).max() < 3.0, summary_line(errors)
