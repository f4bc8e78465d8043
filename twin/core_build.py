"""Build the robot's C firmware core as a host library, once, and load it with ctypes.

The sources are `hardware/firmware/core/*.c`, the same files the Handy Board runs. The library
is compiled with the system C compiler (`$CC`, else `cc` or `gcc`) on first use and cached
under `$MAZELAB_CACHE` (default `~/.cache/mazelab`), keyed by a hash of the sources and flags,
so a changed source is rebuilt and several processes can share one build.
"""

from __future__ import annotations

import ctypes
import functools
import hashlib
import logging
import os
import shutil
import subprocess
import tempfile
from importlib import resources
from pathlib import Path

from mazelab.errors import DeviceError

log = logging.getLogger(__name__)
SOURCES = (
    "protocol.c", "robot_core.c", "motion.c", "align.c", "tick.c", "requests.c", "state_io.c",
    "host_build.c",
)  # fmt: skip
FLAGS = ("-shared", "-fPIC", "-O2", "-fwrapv", "-std=c99")


def core_dir() -> Path:
    """The folder of the firmware core's C sources (inside the installed package)."""
    return Path(str(resources.files("hardware") / "firmware" / "core"))


def compiler() -> str:
    """The C compiler to use; DeviceError in one line when there is none."""
    for name in (os.environ.get("CC"), "cc", "gcc"):
        if name and shutil.which(name):
            return name
    raise DeviceError(
        "no C compiler to build the robot's firmware core for the twin: install one "
        "(Debian: apt-get install gcc) or set CC"
    )


def source_hash() -> str:
    """A hash of the core's sources and the build flags."""
    digest = hashlib.sha256(" ".join(FLAGS).encode())
    for name in SOURCES:
        digest.update((core_dir() / name).read_bytes())
    return digest.hexdigest()[:16]


def library_path() -> Path:
    """Where the built library lives (built now if it is not there yet)."""
    cache = Path(os.environ.get("MAZELAB_CACHE", Path.home() / ".cache" / "mazelab"))
    target = cache / f"mazefw-{source_hash()}.so"
    if target.exists():
        return target
    try:
        cache.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise DeviceError(
            f"cannot make the firmware core's cache {cache} ({exc.strerror or exc}): "
            "set MAZELAB_CACHE to a folder this user can write"
        ) from None
    cc = compiler()
    with tempfile.TemporaryDirectory(dir=cache) as tmp:
        built = Path(tmp) / target.name
        command = [cc, *FLAGS, "-o", str(built), str(core_dir() / "host_build.c")]
        done = subprocess.run(command, capture_output=True, text=True, check=False)
        if done.returncode != 0:
            first = (done.stderr.strip().splitlines() or ["no output"])[0]
            raise DeviceError(f"building the firmware core with {cc} failed: {first}")
        os.replace(built, target)  # atomic: another process may be building the same
    log.info("built the firmware core: %s", target)
    return target


@functools.cache
def load_core() -> ctypes.CDLL:
    """The firmware core library, built if needed (one per process)."""
    lib = ctypes.CDLL(str(library_path()))
    for name in ("core_next_frame", "core_gap", "core_tick", "core_save", "core_load"):
        getattr(lib, name).restype = ctypes.c_int
    lib.core_constant.restype = ctypes.c_int
    lib.core_constant.argtypes = [ctypes.c_int]
    return lib
