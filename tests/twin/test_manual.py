"""`mazelab manual` on the twin: drive, read the sensors, see the camera's position."""

from __future__ import annotations

import io

import pytest

from mazelab.cli.main import main


def test_manual_session_drives_senses_and_sees(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr("sys.stdin", io.StringIO("sense\nn\nwhere\nw\nstatus\nfly\nquit\n"))
    assert main(["manual", "--maze", "lab-6x6-6", "--noise-scale", "0"]) == 0
    out = capsys.readouterr().out
    assert "firmware mazefw-c4-T" in out
    assert "camera: cell [5, 0]" in out, "the robot starts on the start cell"
    assert "blocked N/E/S/W no no yes yes" in out, "south and west of the start are borders"
    assert "move N: MOVED" in out
    assert "camera: cell [4, 0]" in out, "after N the camera sees the next cell north"
    assert "move W: BLOCKED" in out, "the west border is in front of it"
    assert "moves since boot 2, servo trim 0" in out, "no straight squaring yet, no trim"
    assert "unknown command 'fly'" in out
