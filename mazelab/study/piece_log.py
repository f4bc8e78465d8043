"""Where a study piece's log goes: its own folder's `log.txt`, not the terminal, so that a
study's progress bar is not broken up by each run's warnings (a hand lifting the robot, a
link retried) — the report counts them, and the file keeps them."""

from __future__ import annotations

import contextlib
import logging
from collections.abc import Iterator
from pathlib import Path

LOG = "log.txt"
LOGGERS = ("mazelab", "twin", "hardware", "learners")  # the project's own loggers
FORMAT = "%(asctime)s %(levelname)s %(name)s: %(message)s"


@contextlib.contextmanager
def piece_log(folder: Path) -> Iterator[Path]:
    """Meanwhile the project's log records go to `folder`/log.txt (appended: a resumed
    piece adds to it) and not to the terminal; as before afterwards. Yields the file."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / LOG
    handler = logging.FileHandler(path, encoding="utf-8")
    handler.setFormatter(logging.Formatter(FORMAT))
    loggers = [logging.getLogger(name) for name in LOGGERS]
    kept = [(logger.propagate, logger.level) for logger in loggers]
    for logger in loggers:
        logger.addHandler(handler)
        logger.propagate = False
        if logger.getEffectiveLevel() > logging.WARNING:
            logger.setLevel(logging.WARNING)
    try:
        yield path
    finally:
        for logger, (propagate, level) in zip(loggers, kept, strict=True):
            logger.removeHandler(handler)
            logger.propagate = propagate
            logger.setLevel(level)
        handler.close()
