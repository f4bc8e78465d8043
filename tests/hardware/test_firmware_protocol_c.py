"""The firmware core's protocol code, compiled with gcc, against the Python codec."""

from __future__ import annotations

import shutil
import subprocess
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from mazelab.link.frames import Frame, encode
from mazelab.link.parser import FrameParser
from tests.conftest import REPO_ROOT
from tests.mazelab.link.test_protocol import vectors

GCC = shutil.which("gcc") or shutil.which("cc") or "gcc"
HAVE_CC = shutil.which(GCC) is not None
FIRMWARE = str(REPO_ROOT / "hardware" / "firmware")
CORE = str(REPO_ROOT / "hardware" / "firmware" / "core")
HARNESS = str(REPO_ROOT / "tests" / "hardware")
pytestmark = pytest.mark.skipif(not HAVE_CC, reason="no C compiler on this machine")


class Harness:
    """The compiled harness, driven line by line."""

    def __init__(self, binary: Path) -> None:
        self.proc = subprocess.Popen(
            [str(binary)], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True
        )

    def ask(self, line: str) -> list[str]:
        assert self.proc.stdin is not None
        assert self.proc.stdout is not None
        self.proc.stdin.write(line + "\n")
        self.proc.stdin.flush()
        out = []
        while True:
            got = self.proc.stdout.readline().strip()
            if got == "end" or line.startswith(("encode", "crc")):
                if line.startswith(("encode", "crc")):
                    out.append(got)
                return out
            out.append(got)

    def frames(self, data: bytes, flush: bool = False) -> list[Frame]:
        lines = self.ask("feed " + data.hex()) if data else []
        if flush:
            lines += self.ask("flush")
        result = []
        for text in lines:
            _, flags, seq, kind, payload = text.split()
            result.append(
                Frame(
                    int(flags, 16),
                    int(seq, 16),
                    int(kind, 16),
                    b"" if payload == "-" else bytes.fromhex(payload),
                )
            )
        return result

    def close(self) -> None:
        assert self.proc.stdin is not None
        self.proc.stdin.close()
        self.proc.wait(timeout=5)


@pytest.fixture(scope="module")
def harness(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Harness]:
    binary = tmp_path_factory.mktemp("c") / "vectors"
    build = subprocess.run(
        [GCC, "-std=c99", "-Wall", "-Wextra", "-Werror", "-I", CORE,
         f"{HARNESS}/vectors_main.c", "-o", str(binary)],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert build.returncode == 0, f"the firmware's protocol code does not compile:\n{build.stderr}"
    h = Harness(binary)
    yield h
    h.close()


def test_crc_check_value(harness: Harness) -> None:
    assert harness.ask("crc " + b"123456789".hex()) == ["29b1"]


@pytest.mark.parametrize(
    ("name", "raw", "frame"), vectors(), ids=lambda v: v if isinstance(v, str) else ""
)
def test_vectors_encode_and_parse_in_c(
    harness: Harness, name: str, raw: bytes, frame: Frame
) -> None:
    payload = frame.payload.hex() or "-"
    assert harness.ask(f"encode {frame.flags:02x} {frame.seq:02x} {frame.type:02x} {payload}") == [
        raw.hex()
    ]
    assert harness.frames(raw) == [frame], f"{name}: the C parser disagrees"


def test_c_parser_matches_python_on_noisy_streams(harness: Harness) -> None:
    rng = np.random.default_rng(4)
    for trial in range(40):
        parts = []
        for _ in range(6):
            parts.append(rng.integers(0, 256, int(rng.integers(0, 12))).astype(np.uint8).tobytes())
            raw = bytearray(vectors()[int(rng.integers(len(vectors())))][1])
            if rng.random() < 0.3:
                raw[int(rng.integers(len(raw)))] ^= 1 << int(rng.integers(8))
            parts.append(bytes(raw))
        stream = b"".join(parts)
        expected = FrameParser().feed(stream)
        harness.ask("flush")  # start clean
        assert harness.frames(stream) == expected, f"trial {trial}"


def test_c_repairs_a_dropped_byte_like_python(harness: Harness) -> None:
    requests = [f for _, _, f in vectors() if not f.is_reply]
    for frame in requests:
        raw = encode(frame)
        for k in range(len(raw)):
            short = raw[:k] + raw[k + 1 :]
            python = FrameParser(expect="request")
            expected = python.feed(short) + python.flush()
            harness.ask("flush")
            assert harness.frames(short, flush=True) == expected, f"{frame} without byte {k}"


def test_whole_firmware_compiles_against_interactive_c_stubs() -> None:
    check = subprocess.run(
        [GCC, "-std=c99", "-Wall", "-Werror", "-Wno-unused-function", "-fsyntax-only",
         "-I", FIRMWARE, "-I", CORE, "-I", HARNESS, f"{HARNESS}/firmware_check.c"],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert check.returncode == 0, f"the Handy Board firmware does not compile:\n{check.stderr}"
