"""The run folder: config, a step log that survives crashes, atomic checkpoints, summary."""

from __future__ import annotations

import contextlib
import json
import os
import time
from pathlib import Path
from typing import Any

from mazelab.errors import ConfigError
from mazelab.interface.records import COMMAND_INTENTS

CONFIG = "config.yaml"
STEPS = "steps.jsonl"
CHECKPOINT = "checkpoint.json"
SUMMARY = "summary.json"


def new_run_dir(parent: Path, name: str) -> Path:
    """parent/<timestamp>-<name>, not yet created."""
    stamp = time.strftime("%Y%m%d-%H%M%S")
    path = parent / f"{stamp}-{name}"
    k = 1
    while path.exists():
        k += 1
        path = parent / f"{stamp}-{name}-{k}"
    return path


def fresh_folder(out: Path | None, parent: Path, name: str, flag: str = "--out") -> Path:
    """`out` if it is new or empty (else ConfigError), or a new parent/<timestamp>-<name>;
    never one that holds files: nothing is written over."""
    folder = out if out is not None else new_run_dir(parent, name)
    if folder.is_file() or (folder.exists() and any(folder.iterdir())):
        raise ConfigError(flag, f"{folder} is not empty", allowed="a new or empty folder")
    _check_can_make(folder, flag)
    return folder


def _check_can_make(folder: Path, flag: str) -> None:
    """A ConfigError naming `flag` unless `folder` can be made: found out by making it (and
    any missing parents) and taking them away again, so that a command refuses a folder it
    could not write before its work is done, and leaves nothing behind either way."""
    made: list[Path] = []
    for path in (folder, *folder.parents):
        if path.exists():
            break
        made.append(path)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError(
            flag,
            f"cannot make {folder}: {exc.strerror or exc}",
            allowed="a folder this user can write",
        ) from None
    finally:
        for path in made:  # the innermost first
            with contextlib.suppress(OSError):
                path.rmdir()


def write_json_atomic(path: Path, data: Any, indent: int | None = None) -> float:
    """Write a temporary file beside `path`, fsync it, rename it over `path`, fsync the folder
    (`indent` for the files people read, such as summary.json); returns the wall time the
    two fsyncs took [s] (waiting on the disk)."""
    tmp = path.with_name(path.name + ".tmp")
    with tmp.open("w", encoding="utf-8") as handle:
        handle.write(json.dumps(data, indent=indent) + "\n")  # one string: the C encoder
        handle.flush()
        started = time.perf_counter()
        os.fsync(handle.fileno())
        synced_s = time.perf_counter() - started
    os.replace(tmp, path)
    started = time.perf_counter()
    _fsync_dir(path.parent)
    return synced_s + time.perf_counter() - started


def _fsync_dir(folder: Path) -> None:
    fd = os.open(folder, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


_COMPACT = json.JSONEncoder(separators=(",", ":"))  # one encoder: dumps() builds one a call


class StepLog:
    """steps.jsonl: one JSON object a line. Before every command (its intent record) the log
    reaches the file, and with `fsync` the disk: a command's intent, and with it the previous
    command's result, is written before the command leaves; `flush` does the same for a
    checkpoint, and `close` at the end. With `flush_every_s` (the twin, whose checkpoint
    holds the whole simulator and whose resume cuts the log back to it), an intent record
    reaches the file only if the last flush is that old: a reader of the file (the web view)
    sees the records about that late at most."""

    def __init__(self, path: Path, fsync: bool = True, flush_every_s: float = 0.0) -> None:
        self.path = path
        self.fsync = fsync
        self.flush_every_s = flush_every_s
        self._handle = path.open("a", encoding="utf-8")
        self.records = 0
        self.fsync_s = 0.0  # wall time spent in fsync
        self._flushed_s = time.perf_counter()

    def append(self, record: dict[str, Any]) -> None:
        """Write one record; make the log durable if a command follows it."""
        self._handle.write(_COMPACT.encode(record) + "\n")
        self.records += 1
        if record.get("kind") in COMMAND_INTENTS and (
            time.perf_counter() - self._flushed_s >= self.flush_every_s
        ):
            self.flush()

    def flush(self) -> None:
        """Every record so far to the file, and with `fsync` to the disk."""
        self._handle.flush()
        if self.fsync:
            started = time.perf_counter()
            os.fsync(self._handle.fileno())
            self.fsync_s += time.perf_counter() - started
        self._flushed_s = time.perf_counter()

    def close(self) -> None:
        """Make everything durable and close the file."""
        if not self._handle.closed:
            self.flush()
            self._handle.close()

    def cut_to(self, records: int) -> None:
        """Keep the first `records` records (what a checkpoint covers), atomically, and go on
        writing after them."""
        self.close()
        StepLog.truncate(self.path, records)
        self._handle = self.path.open("a", encoding="utf-8")
        self.records = len(StepLog.read(self.path))

    @staticmethod
    def read(path: Path) -> list[dict[str, Any]]:
        """All records; a torn last line (a crash mid-write) is dropped, any other bad line is
        an error naming the file and the line."""
        if not path.exists():
            return []
        lines = path.read_text(encoding="utf-8").split("\n")
        complete = lines[:-1]  # text after the last newline is a torn write (or empty)
        records = []
        for number, line in enumerate(complete, start=1):
            try:
                record = json.loads(line)
            except json.JSONDecodeError:
                raise ConfigError(
                    "steps", f"line {number} is not valid JSON", source=str(path)
                ) from None
            if not isinstance(record, dict):
                raise ConfigError("steps", f"line {number} is not an object", source=str(path))
            records.append(record)
        return records

    @staticmethod
    def truncate(path: Path, records: int) -> None:
        """Keep the first `records` lines (what the checkpoint covers), atomically."""
        kept = StepLog.read(path)[:records]
        tmp = path.with_name(path.name + ".tmp")
        with tmp.open("w", encoding="utf-8") as handle:
            for record in kept:
                handle.write(_COMPACT.encode(record) + "\n")
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)


def read_checkpoint(path: Path) -> dict[str, Any]:
    """checkpoint.json as an object; ConfigError naming the file if it is unreadable."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise ConfigError("checkpoint", f"cannot read: {exc}", source=str(path)) from None
    if not isinstance(data, dict):
        raise ConfigError("checkpoint", "expected an object", source=str(path))
    return data
