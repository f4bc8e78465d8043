"""The real robot's lab assistant: the person at the terminal, asked to set the robot square
on a cell when the loop cannot bring it there itself (`mazelab run --backend real
--ask-for-help`). The run waits for their Enter, then the camera looks again."""

from __future__ import annotations

import logging
import sys
from collections.abc import Callable
from typing import TextIO

from mazelab.directions import Cell, Direction

log = logging.getLogger(__name__)


def _ask(prompt: str, out: TextIO) -> str:
    """The person's answer: a line from standard input, after `prompt` on `out`."""
    out.write(prompt)
    out.flush()
    line = sys.stdin.readline()
    if not line:  # end of input: no one is there to answer
        raise EOFError
    return line


class PersonAtHand:
    """Asks the person at the terminal to set the robot on a cell (a `lab_hand.Place`).

    Args:
        ask: shows a prompt and returns the person's answer (raises EOFError when no one
            can answer, such as a run whose input is not a terminal).
        out: where the prompt goes (standard error: the progress bar's stream).
        can_stand: whether the robot can stand on a cell (the maze file's free cells): no
            one is asked to set it on a cube, as the twin's hand never lifts it onto one.
    """

    def __init__(
        self,
        ask: Callable[[str, TextIO], str] = _ask,
        out: TextIO | None = None,
        can_stand: Callable[[Cell], bool] | None = None,
    ) -> None:
        self.ask = ask
        self.out = out
        self.can_stand = can_stand
        self.asked = 0

    def __call__(self, cell: Cell, facing: Direction | None, why: str) -> bool:
        """Ask for the robot on `cell`, facing `facing`; True once the person says it is
        there, False when no one answers or the cell is a cube's (the run then stops, kept,
        as without a hand)."""
        if self.can_stand is not None and not self.can_stand(cell):
            log.warning("%s, and no one is asked to set the robot on %s, a cube", why, list(cell))
            return False
        way = "" if facing is None else f", facing {facing.name} (the way its firmware believes)"
        prompt = (
            f"\nthe robot needs a hand ({why}): set it square on cell {list(cell)}{way}, "
            "then press Enter (Ctrl-C stops the run, kept): "
        )
        self.asked += 1
        try:
            self.ask(prompt, self.out or sys.stderr)
        except EOFError:
            log.warning("%s, and no one answers at the terminal to set the robot right", why)
            return False
        return True
