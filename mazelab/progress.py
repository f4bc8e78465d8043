"""A plain progress bar on stderr: redrawn in place on a terminal; into a file or a pipe, a
line at every tenth of the work (and at least every minute), so a log stays short."""

from __future__ import annotations

import sys
import time
from typing import TextIO

PIPE_LINE_EVERY_S = 60.0


class Progress:
    """`Progress(total, label)`; call `advance(note)` per finished item and `close()`."""

    def __init__(
        self, total: int, label: str, stream: TextIO | None = None, width: int = 30
    ) -> None:
        self.total = max(total, 1)
        self.label = label
        self.done = 0
        self.stream = stream if stream is not None else sys.stderr
        self.width = width
        self.started = time.perf_counter()
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._last_line = -1.0
        self._last_tenth = -1

    def advance(self, note: str = "", count: int = 1) -> None:
        """Mark `count` more items done and redraw."""
        self.done += count
        self.draw(note)

    def draw(self, note: str = "") -> None:
        """Redraw with the current count (not on a terminal: a line per tenth, or a minute)."""
        elapsed = time.perf_counter() - self.started
        filled = int(self.width * min(self.done, self.total) / self.total)
        bar = "#" * filled + "." * (self.width - filled)
        text = f"{self.label} [{bar}] {self.done}/{self.total} {elapsed:6.1f}s {note}"
        if self._tty:
            self.stream.write("\r" + text[:118].ljust(118))
            self.stream.flush()
        elif (tenth := 10 * min(self.done, self.total) // self.total) > self._last_tenth or (
            elapsed - self._last_line >= PIPE_LINE_EVERY_S
        ):
            self._last_line, self._last_tenth = elapsed, tenth
            self.stream.write(text + "\n")
            self.stream.flush()

    def close(self) -> None:
        """End the bar's line."""
        if self._tty:
            self.stream.write("\n")
            self.stream.flush()
