"""PyBullet, imported once with its start-up banner kept off the terminal."""

from __future__ import annotations

import os
import sys
from types import ModuleType


def _import_quietly() -> ModuleType:
    """Import pybullet with file descriptor 2 pointed at /dev/null (it prints a banner there)."""
    sys.stderr.flush()
    saved = os.dup(2)
    try:
        with open(os.devnull, "w", encoding="utf-8") as null:
            os.dup2(null.fileno(), 2)
            import pybullet

            module: ModuleType = pybullet
            return module
    finally:
        os.dup2(saved, 2)
        os.close(saved)


p = _import_quietly()
