"""Error types; every message is one line that says what is wrong and what is allowed."""

from __future__ import annotations

EXIT_BAD_INPUT = 2
"""The exit status of a command refused for bad input (as argparse uses for usage errors)."""


class MazelabError(Exception):
    """Base of every error mazelab raises on purpose; the CLI prints it as one line."""


class ConfigError(MazelabError, ValueError):
    """Bad input in a file or option: names the source, the field and what is allowed."""

    def __init__(
        self,
        field: str,
        problem: str,
        *,
        allowed: str | None = None,
        source: str | None = None,
        line: int | None = None,
    ) -> None:
        self.field = field
        self.problem = problem
        self.allowed = allowed
        self.source = source
        self.line = line
        super().__init__(self._format())

    def _format(self) -> str:
        where = ""
        if self.source is not None:
            where = self.source if self.line is None else f"{self.source}:{self.line}"
            where += ": "
        text = f"{where}field '{self.field}': {self.problem}"
        if self.allowed is not None:
            text += f" (allowed: {self.allowed})"
        return text

    def located(self, source: str, line: int | None = None) -> ConfigError:
        """A copy of this error that names the file (and line) it came from."""
        return type(self)(
            self.field,
            self.problem,
            allowed=self.allowed,
            source=source,
            line=self.line if line is None else line,
        )


class MazeError(ConfigError):
    """A maze definition is malformed or unsolvable."""


class LinkDown(MazelabError):
    """The robot stopped answering: retries ran out or the link closed."""


class ProtocolError(MazelabError):
    """The robot answered with something the protocol does not allow."""


class DeviceError(MazelabError):
    """A serial port or camera could not be opened or read."""
