"""The live slot across processes: the run writes its latest look into shared memory, the
view's server (a process of its own) reads it.

The run process only copies a frame into the block when at most one picture a
`COPY_EVERY_S` would be shown anyway, and never waits: a seqlock (an odd sequence number while
the block is written) lets the reader retry instead of locking the writer out. Status and
calibration (rare) travel pickled in a small second area with a sequence number of its own.
"""

from __future__ import annotations

import dataclasses
import logging
import pickle
import struct
import time
from multiprocessing import shared_memory
from typing import Any

import numpy as np

from mazelab.directions import Cell
from mazelab.view.live import LiveFeed, Look
from mazelab.vision.types import Calibration, Detection

log = logging.getLogger(__name__)
COPY_EVERY_S = 0.5  # the page shows at most one picture a second
MAX_FRAME_BYTES = 1920 * 1080
META_BYTES = 16 * 1024
# seq, look number, width, height, found, u, v, row, col, confidence
_LOOK = struct.Struct("<QQIIiddiid")
_META = struct.Struct("<QI")  # seq, pickle length
_META_AT = _LOOK.size
_FRAME_AT = _META_AT + _META.size + META_BYTES
_RETRIES = 50


def _buffer(block: shared_memory.SharedMemory) -> memoryview:
    buf = block.buf
    if buf is None:
        raise ValueError(f"view: shared block {block.name} is closed")
    return buf


class SharedFeedWriter(LiveFeed):
    """A LiveFeed that also copies what the view needs into a shared-memory block."""

    def __init__(self) -> None:
        super().__init__()
        self.block = shared_memory.SharedMemory(create=True, size=_FRAME_AT + MAX_FRAME_BYTES)
        self._look_seq = self._meta_seq = 0
        self._copied_s = -COPY_EVERY_S
        self._calibration: Calibration | None = None
        self._write_meta()

    @property
    def name(self) -> str:
        """The block's name, for the reader."""
        return self.block.name

    @property
    def calibration(self) -> Calibration | None:
        """The calibration the detector uses (shared once, when it changes)."""
        return getattr(self, "_calibration", None)

    @calibration.setter
    def calibration(self, value: Calibration | None) -> None:
        if value is not getattr(self, "_calibration", None):
            self._calibration = value
            if hasattr(self, "block"):
                self._write_meta()

    def publish_detection(self, detection: Detection) -> None:
        """What the detector found; the look is copied out if a picture is due."""
        super().publish_detection(detection)
        now = time.monotonic()
        look = self.look
        if look is None or now - self._copied_s < COPY_EVERY_S:
            return
        self._copied_s = now
        self._write_look(look)

    def set_status(self, status: str, reason: str = "") -> None:
        """running, finished or stopped (with the reason), shared at once."""
        super().set_status(status, reason)
        if self.look is not None:
            self._write_look(self.look)
        self._write_meta()

    def close(self) -> None:
        """Free the block (the reader has stopped)."""
        self.block.close()
        self.block.unlink()

    def _write_look(self, look: Look) -> None:
        frame = np.ascontiguousarray(look.frame, dtype=np.uint8)
        height, width = frame.shape[:2]
        if frame.ndim != 2 or frame.nbytes > MAX_FRAME_BYTES:
            return
        det = look.detection or Detection.not_found()
        row, col = det.cell if det.cell is not None else (-1, -1)
        buf = _buffer(self.block)
        self._look_seq += 1  # odd: being written
        struct.pack_into("<Q", buf, 0, self._look_seq)
        np.frombuffer(buf, np.uint8, frame.size, _FRAME_AT)[:] = frame.ravel()
        self._look_seq += 1
        _LOOK.pack_into(
            buf, 0, self._look_seq, look.number, width, height, int(det.found),
            det.u, det.v, row, col, det.confidence,
        )  # fmt: skip

    def _write_meta(self) -> None:
        calibration = self._calibration
        # its fields only: cached per-pixel masks would not fit (and the reader rebuilds them)
        slim = None if calibration is None else dataclasses.replace(calibration)
        meta = {"status": self.status, "reason": self.reason, "calibration": slim}
        data = pickle.dumps(meta)
        if len(data) > META_BYTES:
            log.warning("view: calibration too large to share (%d bytes)", len(data))
            data = pickle.dumps({**meta, "calibration": None})
        buf = _buffer(self.block)
        self._meta_seq += 1
        _META.pack_into(buf, _META_AT, self._meta_seq, 0)
        buf[_META_AT + _META.size : _META_AT + _META.size + len(data)] = data
        self._meta_seq += 1
        _META.pack_into(buf, _META_AT, self._meta_seq, len(data))


class SharedFeedReader:
    """The LiveFeed's reading side (`look`, `calibration`, `status`, `reason`) on a block a
    SharedFeedWriter in another process fills."""

    def __init__(self, name: str) -> None:
        self.block = shared_memory.SharedMemory(name=name)
        self._look: Look | None = None
        self._look_seq = 0
        self._meta: dict[str, Any] = {"status": "starting", "reason": "", "calibration": None}
        self._meta_seq = 0

    @property
    def look(self) -> Look | None:
        """The latest look the writer copied out (None before the first)."""
        buf = _buffer(self.block)
        for _ in range(_RETRIES):
            seq = struct.unpack_from("<Q", buf, 0)[0]
            if seq == self._look_seq:
                return self._look
            if seq % 2:
                time.sleep(0.001)
                continue
            fields = _LOOK.unpack_from(buf, 0)
            width, height = fields[2], fields[3]
            frame = np.frombuffer(buf, np.uint8, width * height, _FRAME_AT).reshape(height, width)
            frame = frame.copy()
            if struct.unpack_from("<Q", buf, 0)[0] != seq:
                continue
            found, u, v, row, col, confidence = fields[4:]
            cell: Cell | None = None if row < 0 else (row, col)
            detection = Detection(bool(found), u, v, cell, confidence)
            self._look, self._look_seq = Look(fields[1], frame, detection), seq
            return self._look
        return self._look

    def _read_meta(self) -> dict[str, Any]:
        buf = _buffer(self.block)
        for _ in range(_RETRIES):
            seq, length = _META.unpack_from(buf, _META_AT)
            if seq == self._meta_seq:
                return self._meta
            if seq % 2:
                time.sleep(0.001)
                continue
            data = bytes(buf[_META_AT + _META.size : _META_AT + _META.size + length])
            if _META.unpack_from(buf, _META_AT)[0] != seq:
                continue
            meta: dict[str, Any] = pickle.loads(data)  # what _write_meta pickled
            self._meta, self._meta_seq = meta, seq
            return self._meta
        return self._meta

    @property
    def calibration(self) -> Calibration | None:
        """The run's calibration (None before the first detection)."""
        calibration: Calibration | None = self._read_meta()["calibration"]
        return calibration

    @property
    def status(self) -> str:
        """starting, running, finished or stopped."""
        return str(self._read_meta()["status"])

    @property
    def reason(self) -> str:
        """Why the run stopped ('' otherwise)."""
        return str(self._read_meta()["reason"])

    def close(self) -> None:
        """Detach from the block."""
        self._look = None
        self.block.close()
