"""PyBullet, imported once with its start-up banner kept off the terminal; and a way to keep
its C code's other prints off it too."""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterator
from types import ModuleType


@contextlib.contextmanager
def c_output_off(fd: int) -> Iterator[None]:
    """File descriptor `fd` (1 stdout, 2 stderr) pointed at /dev/null meanwhile: PyBullet's C
    code prints there past Python's streams."""
    (sys.stdout if fd == 1 else sys.stderr).flush()
    saved = os.dup(fd)
    try:
        with open(os.devnull, "w", encoding="utf-8") as null:
            os.dup2(null.fileno(), fd)
            yield
    finally:
        os.dup2(saved, fd)
        os.close(saved)


def _import_quietly() -> ModuleType:
    """Import pybullet with its banner (on file descriptor 2) kept off the terminal."""
    with c_output_off(2):
        import pybullet

        module: ModuleType = pybullet
    return module


p = _import_quietly()
