"""`mazelab twin serve --pty` in a subprocess, for the tests that reach it through pyserial."""

from __future__ import annotations

import contextlib
import subprocess
import sys
from collections.abc import Iterator
from dataclasses import dataclass


@dataclass
class ServedTwin:
    """What the server printed: its device, its camera's snapshot and stream URLs (with
    --camera-port) and, once it has been stopped, its last line (what it served and lost)."""

    banner: str
    device: str
    camera_url: str | None = None
    stream_url: str | None = None
    closing: str = ""


@contextlib.contextmanager
def twin_served(*options: str) -> Iterator[ServedTwin]:
    """`mazelab twin serve --pty OPTIONS`, stopped (SIGTERM) when the block ends."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "mazelab", "twin", "serve", "--pty", *options],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        assert proc.stdout is not None
        banner = proc.stdout.readline()
        assert banner.startswith("twin robot on /dev/"), f"unexpected banner {banner!r}"
        served = ServedTwin(banner, banner.split()[3])
        if "--camera-port" in options:
            camera = proc.stdout.readline()
            assert camera.startswith("camera on snapshot:http://"), camera
            served.camera_url = camera.split()[2]
            served.stream_url = camera.split()[-1].rstrip(")")
        yield served
    finally:
        proc.terminate()
        out, _ = proc.communicate(timeout=10)
    lines = out.strip().splitlines()
    served.closing = lines[-1] if lines else ""
