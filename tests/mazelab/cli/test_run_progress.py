"""`mazelab run`'s progress note: a finished trial in its own words, the running one so far."""

from __future__ import annotations

from mazelab.cli.run import progress_note
from mazelab.interface.state import LoopState


def test_a_trial_just_finished_is_named_with_its_actions() -> None:
    state = LoopState((4, 0), trial=3, steps_in_trial=0, total_actions=636)
    state.actions_per_trial = [170, 200, 266]
    assert progress_note(state, 10) == "trial 3 took 266 actions, 636 in all"


def test_the_running_trial_counts_its_actions_so_far() -> None:
    state = LoopState((4, 1), trial=3, steps_in_trial=12, total_actions=648)
    state.actions_per_trial = [170, 200, 266]
    assert progress_note(state, 10) == "trial 4, 12 actions so far, 648 in all"


def test_before_the_first_action_the_first_trial_is_running() -> None:
    assert progress_note(LoopState((14, 0)), 10) == "trial 1, 0 actions so far, 0 in all"
