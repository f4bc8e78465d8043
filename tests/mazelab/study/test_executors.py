"""The local pool's count of running pieces, as the progress line reports it: what is left
after each finished piece, never more than the pieces left, 0 at the end."""

from __future__ import annotations

from typing import Any

import pytest

from mazelab.study.executors import LocalPool


def square(spec: int) -> dict[str, Any]:
    """A piece of work a spawned worker can import."""
    return {"key": str(spec), "status": "ok", "value": spec * spec}


@pytest.mark.slow  # a spawned pool takes seconds to start
def test_the_running_count_is_what_is_left_after_each_finished_piece() -> None:
    pool = LocalPool(jobs=2, work=square)
    specs = [1, 2, 3]
    seen = []
    for done, record in enumerate(pool.run(specs), start=1):
        left = len(specs) - done
        assert pool.running <= min(2, left), f"{pool.running} running with {left} left"
        seen.append(record["value"])
    assert sorted(seen) == [1, 4, 9], seen
    assert pool.running == 0
