"""The collector's settings during a run's loop, and their restoring."""

from __future__ import annotations

import gc

import pytest

from mazelab.runs.collector import YOUNG_THRESHOLD, quiet_collector


def test_the_loop_freezes_the_set_up_and_collects_less_often_then_restores() -> None:
    before = gc.get_threshold()
    set_up: list[list[int]] = [[] for _ in range(1000)]  # built before the loop
    with quiet_collector():
        assert gc.get_threshold()[0] == YOUNG_THRESHOLD, gc.get_threshold()
        assert gc.get_threshold()[1:] == before[1:], "only the youngest generation changes"
        assert gc.get_freeze_count() >= len(set_up), "the set-up is left out of the passes"
    assert gc.get_threshold() == before, "thresholds restored"
    assert gc.get_freeze_count() == 0, "nothing left frozen"


def test_what_a_caller_froze_stays_frozen() -> None:
    gc.freeze()
    try:
        frozen = gc.get_freeze_count()
        with quiet_collector():
            pass
        assert gc.get_freeze_count() >= frozen, "the caller's frozen objects were unfrozen"
    finally:
        gc.unfreeze()


def test_settings_are_restored_when_the_loop_raises() -> None:
    before = gc.get_threshold()
    with pytest.raises(KeyboardInterrupt), quiet_collector():
        raise KeyboardInterrupt
    assert gc.get_threshold() == before
    assert gc.get_freeze_count() == 0


def test_a_cycle_made_in_the_loop_is_still_collected() -> None:
    with quiet_collector():
        cycle: list[object] = []
        cycle.append(cycle)
        del cycle
        assert gc.collect() >= 1, "a cycle made during the loop is garbage like any other"
