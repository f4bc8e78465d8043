"""A study piece's log goes to its folder, not the terminal, and only while the piece runs."""

from __future__ import annotations

import logging
from pathlib import Path

import pytest

from mazelab.study.piece_log import piece_log


def test_a_pieces_warnings_go_to_its_folder_and_not_the_terminal(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    terminal = logging.StreamHandler()  # what the command line sets up: the root's handler
    logging.getLogger().addHandler(terminal)
    try:
        with piece_log(tmp_path / "piece") as path:
            logging.getLogger("mazelab.interface.lab_hand").warning("placed on [4, 5] by hand")
            logging.getLogger("twin.world").warning("the twin's own")
            logging.getLogger("mazelab.link").info("below the level: not written")
        logging.getLogger("mazelab.runs").warning("after the piece")
    finally:
        logging.getLogger().removeHandler(terminal)
    written = path.read_text(encoding="utf-8")
    assert "WARNING mazelab.interface.lab_hand: placed on [4, 5] by hand" in written, written
    assert "twin.world: the twin's own" in written, written
    assert "not written" not in written and "after the piece" not in written, written  # noqa: PT018
    err = capsys.readouterr().err
    assert "by hand" not in err, f"the piece's warning reached the terminal: {err!r}"
    assert "after the piece" in err, "logging to the terminal was not restored after the piece"
    assert logging.getLogger("mazelab").propagate, "the project's logger still does not propagate"


def test_a_resumed_piece_adds_to_its_log(tmp_path: Path) -> None:
    for word in ("first", "second"):
        with piece_log(tmp_path) as path:
            logging.getLogger("mazelab").warning(word)
    lines = path.read_text(encoding="utf-8").splitlines()
    assert [line.rsplit(" ", 1)[-1] for line in lines] == ["first", "second"], lines
