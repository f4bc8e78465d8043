"""Every benchmark under bench/ still runs to its end in its quick form and prints its
figures against its targets: the speed figures in the docs come from these scripts, so one
that no longer runs would leave them unreproducible. The figures themselves are not judged
here (speed is measured, never asserted in tests)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys

import pytest

from tests.conftest import REPO_ROOT

QUICK_ARGS = {  # each bench, its quick arguments, and a line its last part prints
    "protocol": (["--quick"], "target: >= 0.80 of the loss-free rate"),
    "twin": (["--quick"], "target: a 512x480 frame in <= 30 ms"),
    "learners": (["--quick"], "whole table:"),
    "run": (["--quick"], "durable intent record"),
    "study": (["--runs", "2", "--trials", "1"], "scaling 1 -> 2 workers"),
    "view": (["--quick", "--repeats", "1"], "record write -> arrival"),
    "vision": (["--poses", "20", "--only", "webcam"], "targets: tracking <= 1 ms"),
    "firmware": ([], "the longest tick:"),
}
NEEDS_AVR = {"firmware"}  # built with avr-gcc, run in simavr


@pytest.mark.slow
@pytest.mark.parametrize("name", list(QUICK_ARGS))
def test_each_bench_runs_to_its_end(name: str) -> None:
    args, last_words = QUICK_ARGS[name]
    if name in NEEDS_AVR and not (shutil.which("avr-gcc") and shutil.which("simavr")):
        if os.environ.get("MAZELAB_REQUIRE_AVR"):
            pytest.fail("MAZELAB_REQUIRE_AVR is set but avr-gcc or simavr is missing")
        pytest.skip("avr-gcc and simavr are missing (apt-get install gcc-avr avr-libc simavr)")
    done = subprocess.run(
        [sys.executable, "-m", f"bench.{name}", *args],
        cwd=REPO_ROOT, capture_output=True, text=True, timeout=600, check=False,
    )  # fmt: skip
    out = done.stdout
    assert done.returncode == 0, f"bench.{name} exited {done.returncode}: {done.stderr[-2000:]}"
    assert out.startswith("machine: "), f"bench.{name} names no machine: {out[:200]}"
    assert last_words in out, f"bench.{name} stopped short of {last_words!r}:\n{out}"
