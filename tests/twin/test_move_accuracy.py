"""One MOVE's accuracy on the twin, against its true pose: the squaring on the tape takes
out most of the timed turn's heading error, and a noise-free move ends within a few
millimetres of the next centre's line (a corridor leaves 19 mm each side). On a walk with
servo drift the firmware's trim evens the servos out."""

from __future__ import annotations

import numpy as np
import pytest

from twin.move_accuracy import move_errors, summary_line, walk_errors, walk_line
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


@pytest.mark.slow
@pytest.mark.parametrize("drift", [0.03, -0.03])
def test_on_a_walk_with_servo_drift_the_trim_takes_out_the_veer(drift: float) -> None:
    """3% drift veers an untrimmed robot about 2–3° a move (the walk without the trim:
    heading mean -2.9° for +3%, +1.6° for -3%, and it strayed 30 and 17 times in 400
    moves). The trim must learn the side (the faster servo, the left for drift > 0) and take
    the veer out of the later moves."""
    walk = walk_errors(TwinConfig(seed=1, drift=drift), moves=80, seed=1)
    assert len(walk.heading_deg) >= 70, walk_line([walk])
    assert walk.trim_per_mille * np.sign(drift) >= 12, (
        f"the trim should slow the faster servo by about 1.5-3%: {walk_line([walk])}"
    )
    later = np.array(walk.heading_deg[40:])
    assert abs(later.mean()) < 1.0, f"the later moves still veer: {walk_line([walk])}"
    assert walk.strays <= 3, f"strayed too often: {walk_line([walk])}"


@pytest.mark.slow
def test_a_walk_switched_off_and_on_keeps_learning_the_trim() -> None:
    """Every 6 moves the robot is switched off and on: rebooted, it keeps the trim and goes
    on learning it (34 per mille after 60 moves with 3% drift, no stray); a new download
    every 6 moves starts over each time (0 at the end, 2 strays)."""
    drift = TwinConfig(seed=1, drift=0.03)
    rebooted = walk_errors(drift, moves=60, seed=1, power_cycle_every=6)
    reloaded = walk_errors(drift, moves=60, seed=1, power_cycle_every=6, reload=True)
    assert rebooted.trim_per_mille >= 24, f"the reboots lost the trim: {walk_line([rebooted])}"
    assert reloaded.trim_per_mille <= rebooted.trim_per_mille - 12, (
        f"a new download should start the trim over: {walk_line([reloaded])}"
    )
    assert rebooted.strays <= 1, f"the kept trim should keep it on line: {walk_line([rebooted])}"
