"""The garbage collector during a run: what was built before the loop is left out of its
passes, and its youngest generation is collected less often.

A run allocates many short-lived objects a step (frames, readings, records) and keeps the
big set-up (the simulator, the learner's tables, the plotting library) for its whole life;
by default every few hundred allocations start a pass and the older passes walk all of it
again. Nothing here frees less: reference counting frees the step's objects as before, and
cycles are still collected, in fewer and smaller passes.
"""

from __future__ import annotations

import contextlib
import gc
from collections.abc import Iterator

YOUNG_THRESHOLD = 20_000  # allocations between passes over the youngest generation (700)


@contextlib.contextmanager
def quiet_collector() -> Iterator[None]:
    """Freeze what exists now out of the collector's passes and collect the youngest
    generation every YOUNG_THRESHOLD allocations; both restored on leaving (a caller that
    had frozen objects itself keeps them, and these, frozen)."""
    thresholds = gc.get_threshold()
    frozen_before = gc.get_freeze_count()
    gc.freeze()
    gc.set_threshold(YOUNG_THRESHOLD, thresholds[1], thresholds[2])
    try:
        yield
    finally:
        gc.set_threshold(*thresholds)
        if not frozen_before:
            gc.unfreeze()
