"""`mazelab manual` on the twin: drive, read the sensors, see the camera's position."""

from __future__ import annotations

import io
import math

import pytest

from mazelab.cli.main import main
from mazelab.interface.backends import open_backend
from mazelab.interface.manual import ManualSession
from mazelab.maze.io import load_maze
from mazelab.runs.config import RunConfig
from mazelab.runs.settings import TwinSettings


def test_manual_session_drives_senses_and_sees(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr("sys.stdin", io.StringIO("sense\nn\nwhere\nw\nstatus\nfly\nquit\n"))
    assert main(["manual", "--maze", "lab-6x6-6", "--noise-scale", "0"]) == 0
    out = capsys.readouterr().out
    assert "firmware mazefw-c8-T" in out
    assert "camera: cell [5, 0]" in out, "the robot starts on the start cell"
    assert "blocked N/E/S/W no no yes yes" in out, "south and west of the start are borders"
    assert "move N: MOVED" in out
    assert "camera: cell [4, 0]" in out, "after N the camera sees the next cell north"
    assert "move W: BLOCKED" in out, "the west border is in front of it"
    assert "moves since boot 2, servo trim 0" in out, "no straight squaring yet, no trim"
    assert "servo trim 0, control period not timed" in out, "the twin steps once a period"
    assert "unknown command 'fly'" in out


def test_after_a_reboot_manual_moves_keep_their_ways_on_the_floor() -> None:
    """A robot that rebooted believes N wherever it faces: `n` still drives it north, the
    session says it rebooted, and the heading and blocked ways it prints are the floor's."""
    config = RunConfig(maze="lab-6x6-6", twin=TwinSettings(noise_scale=0.0))
    maze = load_maze(config.maze)
    session = ManualSession(open_backend(config, maze), maze)
    try:
        assert "move E: MOVED" in (session.execute("e") or "")  # on [5, 1], facing east
        session.backend.twin.firmware.reboot()
        out = session.execute("n") or ""
        assert out.startswith("the robot rebooted"), out
        assert "move N: MOVED" in out, out
        assert "heading N" in out, f"the heading printed should be the floor's: {out}"
        assert "camera: cell [4, 1]" in out, f"n after the reboot went another way: {out}"
        again = session.execute("n") or ""  # a command of its own, in the rebooted frame
        assert "camera: cell [3, 1]" in again, f"the next n went another way: {again}"
        assert "move S: MOVED" in (session.execute("s") or ""), "back to [4, 1]"
        sensed = session.execute("sense") or ""
        assert "heading S (it believes E: it rebooted)" in sensed, sensed
        assert "blocked N/E/S/W no yes no no" in sensed, f"the cube east of [4, 1]: {sensed}"
    finally:
        session.close()


def test_manual_trim_reads_sets_and_refuses_past_the_limit() -> None:
    config = RunConfig(maze="lab-6x6-6", twin=TwinSettings(noise_scale=0.0))
    maze = load_maze(config.maze)
    session = ManualSession(open_backend(config, maze), maze)
    try:
        assert session.execute("trim") == "servo trim 0"
        assert session.execute("trim 24") == "set: servo trim 2.4% (the left servo slowed)"
        assert session.backend.twin.firmware.trim_per_mille == 24, "the C core holds it"
        refused = session.execute("trim 99") or ""
        assert refused == (
            "field 'trim': 99 (allowed: an integer from -60 to 60); the trim is unchanged"
        ), refused
        assert (session.execute("trim 1 2") or "").startswith("trim takes one number")
        assert session.execute("TRIM") == "servo trim 2.4% (the left servo slowed)"
        assert session.execute("trim 0") == "set: servo trim 0"
    finally:
        session.close()


def test_manual_align_squares_an_askew_robot_and_says_where_it_is() -> None:
    """`align` in the manual mode: a robot set 30° askew on the start cell turns a full
    turn and stops square, facing N as it believed; the camera then places it."""
    config = RunConfig(maze="lab-6x6-6", twin=TwinSettings(noise_scale=0.0))
    maze = load_maze(config.maze)
    session = ManualSession(open_backend(config, maze), maze)
    try:
        world = session.backend.twin.world
        world.place_robot(maze.start, yaw_error_rad=math.radians(30.0))
        out = session.execute("align") or ""
        assert out.startswith("align: SQUARED in "), out
        assert ", heading N, " in out, out
        assert "camera: cell [5, 0]" in out, out
        off = (math.degrees(world.true_pose()[2]) + 45.0) % 90.0 - 45.0
        assert abs(off) < 8.0, f"left {off:.1f}° off a way"
    finally:
        session.close()
