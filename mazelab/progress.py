"""A plain progress bar on stderr: redrawn in place on a terminal, a line a step otherwise."""

from __future__ import annotations

import sys
import time
from typing import TextIO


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

    def advance(self, note: str = "", count: int = 1) -> None:
        """Mark `count` more items done and redraw."""
        self.done += count
        self.draw(note)

    def draw(self, note: str = "") -> None:
        """Redraw with the current count (on a pipe: at most one line every 2 seconds)."""
        elapsed = time.perf_counter() - self.started
        filled = int(self.width * min(self.done, self.total) / self.total)
        bar = "#" * filled + "." * (self.width - filled)
        text = f"{self.label} [{bar}] {self.done}/{self.total} {elapsed:6.1f}s {note}"
        if self._tty:
            self.stream.write("\r" + text[:118].ljust(118))
            self.stream.flush()
        elif self.done >= self.total or elapsed - self._last_line >= 2.0:
            self._last_line = elapsed
            self.stream.write(text + "\n")
            self.stream.flush()

    def close(self) -> None:
        """End the bar's line."""
        if self._tty:
            self.stream.write("\n")
            self.stream.flush()
