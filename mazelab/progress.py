"""A plain progress bar on stderr: redrawn in place on a terminal (at most ten times a
second, and whenever the count moves); into a file or a pipe, a line at every tenth of the
work (and at least every minute), so a log stays short."""

from __future__ import annotations

import sys
import time
from typing import TextIO

PIPE_LINE_EVERY_S = 60.0
TTY_REDRAW_EVERY_S = 0.1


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
        self._drawn_at = -1.0  # on a terminal: when the bar was last redrawn,
        self._drawn_done = -1  # at which count,
        self._held: str | None = None  # and the note of a redraw held back since

    def advance(self, note: str = "", count: int = 1) -> None:
        """Mark `count` more items done and redraw."""
        self.done += count
        self.draw(note)

    def draw(self, note: str = "") -> None:
        """Redraw with the current count: on a terminal when the count moved or a tenth of a
        second passed (else held back until then, or `close()`); into a file, a line per
        tenth of the work or per minute."""
        elapsed = time.perf_counter() - self.started
        if self._tty:
            if self.done == self._drawn_done and elapsed - self._drawn_at < TTY_REDRAW_EVERY_S:
                self._held = note
                return
            self._drawn_at, self._drawn_done, self._held = elapsed, self.done, None
            self.stream.write("\r" + self._text(note, elapsed)[:118].ljust(118))
            self.stream.flush()
        elif (tenth := 10 * min(self.done, self.total) // self.total) > self._last_tenth or (
            elapsed - self._last_line >= PIPE_LINE_EVERY_S
        ):
            self._last_line, self._last_tenth = elapsed, tenth
            self.stream.write(self._text(note, elapsed) + "\n")
            self.stream.flush()

    def _text(self, note: str, elapsed_s: float) -> str:
        filled = int(self.width * min(self.done, self.total) / self.total)
        bar = "#" * filled + "." * (self.width - filled)
        return f"{self.label} [{bar}] {self.done}/{self.total} {elapsed_s:6.1f}s {note}"

    def close(self) -> None:
        """End the bar's line (on a terminal, after a redraw held back)."""
        if self._tty:
            if self._held is not None:
                self._drawn_done = -1  # the count is drawn whatever the time
                self.draw(self._held)
            self.stream.write("\n")
            self.stream.flush()
