"""PyBullet, imported once with its start-up banner kept off the terminal; a way to keep its C
code's other prints off it too; and `BulletClient`, one physics server that takes every call."""

from __future__ import annotations

import contextlib
import functools
import os
import sys
from collections.abc import Iterator
from types import ModuleType
from typing import Any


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


# PyBullet's functions that take no client: pure maths on their arguments
_CLIENTLESS = frozenset(
    {
        "computeProjectionMatrixFOV",
        "computeViewMatrix",
        "getEulerFromQuaternion",
        "getMatrixFromQuaternion",
        "getQuaternionFromEuler",
        "invertTransform",
        "multiplyTransforms",
    }
)


class BulletClient:
    """One PyBullet physics server of this process: every PyBullet function called through
    it goes to this server (its `physicsClientId` passed for you), and `close` disconnects it
    once. Constants and the client-less maths read through as they are.

    Args:
        mode: `p.DIRECT` (headless) or `p.GUI` (a window).
    """

    def __init__(self, mode: int | None = None) -> None:
        self.id = int(p.connect(p.DIRECT if mode is None else mode))

    def __getattr__(self, name: str) -> Any:
        attribute = getattr(p, name)
        if (
            not callable(attribute)
            or isinstance(attribute, type)  # `error`: an exception class, not a call
            or name in _CLIENTLESS
            or name in ("connect", "disconnect")
        ):
            return attribute
        bound = functools.partial(attribute, physicsClientId=self.id)
        setattr(self, name, bound)  # found in the instance from now on, without this lookup
        return bound

    @property
    def connected(self) -> bool:
        """Whether `close` has not been called yet."""
        return self.id >= 0

    def close(self) -> None:
        """Disconnect the server (once; later calls through it fail)."""
        if self.id < 0:
            return
        p.disconnect(physicsClientId=self.id)
        self.id = -1
        for name in [k for k, v in vars(self).items() if isinstance(v, functools.partial)]:
            delattr(self, name)
