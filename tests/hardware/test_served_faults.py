"""`mazelab twin serve` with the twin's faults: a lab's host rehearsed through pyserial
against a robot that loses bytes, misses tape, reboots or falls silent, and a lab run
resumed with its robot on another port."""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

import pytest

from hardware.serial_link import SerialLink
from mazelab.cli.main import main
from mazelab.directions import Direction
from mazelab.errors import ConfigError
from mazelab.link.client import RobotClient
from mazelab.link.frames import Frame, MsgType, airtime_s, encode, make_flags
from mazelab.link.results import MoveOutcome
from mazelab.maze.io import load_maze
from mazelab.runs.config import RunConfig
from mazelab.runs.launch import start_run
from mazelab.runs.settings import LabSettings
from tests.hardware.serving import ServedTwin, twin_served
from twin.pty_server import PtyServer
from twin.sim_link import LinkFaults
from twin.world import TwinConfig


def _server(faults: LinkFaults, seed: int = 0) -> PtyServer:
    return PtyServer(load_maze("lab-6x6-6"), TwinConfig(seed=seed), baud=300, faults=faults)


def test_a_lost_byte_never_arrives_but_takes_its_airtime() -> None:
    server = _server(LinkFaults(drop_byte=1.0))
    try:
        server._arrive(b"\x55\xa7\x04", 1.0)
        server._queue(b"\x55\x01", 1.0)
        got, last, from_host = server.air.at_robot(10.0)
        assert (got, last, from_host) == (b"", None, False), "every byte lost, none arrives"
        assert not server.air.to_host, "nor the host"
        assert server.air.robot_free_at == pytest.approx(1.0 + 3 * airtime_s(1, 300)), (
            "the lost bytes still held the air for their airtime"
        )
        counted = server.counters
        assert (counted.bytes_to_robot, counted.bytes_to_host, counted.dropped) == (3, 2, 5)
    finally:
        server.close()


def test_the_same_seed_loses_the_same_bytes() -> None:
    lost = []
    for seed in (4, 4, 5):
        server = _server(LinkFaults(drop_byte=0.5), seed)
        try:
            server._arrive(bytes(range(64)), 0.0)
            lost.append(set(range(64)) - set(server.air.at_robot(100.0)[0]))
        finally:
            server.close()
    assert lost[0] == lost[1], "one seed, one pattern of losses"
    assert lost[0] != lost[2], "another seed, another pattern"
    assert 16 <= len(lost[0]) <= 48, f"about half of 64 lost at 0.5: {len(lost[0])}"


def test_a_reboot_comes_only_to_an_idle_robot() -> None:
    server = _server(LinkFaults(reboot=1.0))
    try:
        firmware = server.robot.firmware
        boot_id = firmware.boot_id
        server._maybe_reboot()
        assert server.counters.reboots == 1
        assert firmware.boot_id != boot_id, "a rebooted robot draws a new boot id"
    finally:
        server.close()


def test_an_echo_sends_each_byte_back_to_its_sender_as_it_leaves_lost_or_not() -> None:
    server = PtyServer(load_maze("lab-6x6-6"), TwinConfig(seed=0), faults=LinkFaults(
        drop_byte=1.0), echo=True)  # fmt: skip
    try:
        byte_s = airtime_s(1, 300)
        server._arrive(b"abc", 1.0)
        assert server.air.at_robot(10.0)[0] == b"", "the radio lost every byte to the robot"
        assert [t for t, _ in server.air.echoes] == pytest.approx(
            [1.0 + byte_s, 1.0 + 2 * byte_s, 1.0 + 3 * byte_s]
        ), "each byte is heard back as it leaves the host's transmitter"
        server.air.to_host.append((1.0 + 1.5 * byte_s, ord("R")))  # a robot's byte between
        server._write_due(1.0 + 2.5 * byte_s)
        first = os.read(server._slave, 64)  # what the host's end of the pty reads
        server._write_due(10.0)
        assert (first, os.read(server._slave, 64)) == (b"aRb", b"c"), (
            "the host hears the air in the order the bytes came off it"
        )
        server._queue(b"xy", 20.0)  # the robot's reply: lost to the host, heard by itself
        assert not server.air.to_host, "lost on the way to the host"
        server._arrive(b"h", 20.0 + 0.5 * byte_s)  # the host's byte, between the two
        server.air.faults = LinkFaults()
        got, last, from_host = server.air.at_robot(20.0 + 1.5 * byte_s)
        assert (got, from_host) == (b"x", False), "the robot hears its own bytes; h was lost"
        assert last == pytest.approx(20.0 + byte_s)
        assert server.air.at_robot(30.0)[0] == b"y"
        assert (server.air.echoed_to_host, server.air.echoed_to_robot) == (4, 2), "every byte sent"
    finally:
        server.close()


def test_a_fault_the_pty_does_not_model_is_refused() -> None:
    with pytest.raises(ConfigError, match="drop_byte, reboot and disconnect_at_s"):
        _server(LinkFaults(flip_bit=0.1))


@pytest.mark.parametrize(
    ("options", "named"),
    [
        (["--byte-loss", "2"], "--byte-loss"),
        (["--drift", "0.7"], "--drift"),
        (["--camera-profile", "webcam"], "--camera-profile"),
        (["--camera-drops", "0.1"], "--camera-drops"),
        (["--idle-noise", "1.5"], "--idle-noise"),
        (["--camera-port", "0", "--camera-drops", "1"], "--camera-drops"),
    ],
)
def test_serve_refuses_a_bad_fault_in_one_line(
    options: list[str], named: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["twin", "serve", "--pty", *options]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1, f"one line: {err!r}"
    assert named in err, f"the option named: {err!r}"


@pytest.mark.slow
def test_a_served_twin_with_faults_misses_tape_and_loses_bytes_through_pyserial() -> None:
    """Every tape crossing unseen: the MOVE times out, once however often the lossy radio
    makes the host retry; the server counts the bytes it lost."""
    options = ("--maze", "lab-6x6-6", "--speed", "50", "--noise-scale", "0", "--seed", "3",
               "--line-miss", "1", "--byte-loss", "0.1")  # fmt: skip
    with twin_served(*options) as twin:
        assert "line miss 1.0, byte loss 0.1" in twin.banner, twin.banner
        link = SerialLink(twin.device, 300)
        try:
            client = RobotClient(link)
            client.hello()
            assert client.move(Direction.N).outcome is MoveOutcome.TIMEOUT, "no tape seen"
            assert client.status().moves == 1, "the move ran once"
            retried = client.stats.retries + client.stats.repaired
        finally:
            link.close()
    lost = re.search(r"(\d+) lost on the air, (\d+) reboots", twin.closing)
    assert lost is not None, f"the server's last line: {twin.closing!r}"
    assert int(lost[1]) > 0, f"the radio lost bytes: {twin.closing!r}"
    assert int(lost[2]) == 0, f"no reboot was asked for: {twin.closing!r}"
    assert retried > 0, "the host retried or repaired what the radio lost"


def test_the_served_twin_is_built_as_its_settings_say() -> None:
    from mazelab.interface.backends import twin_pty_server
    from mazelab.runs.settings import TwinSettings
    from mazelab.vision.camera_profile import load_camera_profile

    settings = TwinSettings(drift=0.02, line_miss=0.05, surface="rough", byte_loss=0.1,
                            reboots=0.01, camera_profile="webcam")  # fmt: skip
    server = twin_pty_server(load_maze("lab-6x6-6"), 7, settings, speed=1.0, baud=300)
    try:
        built = server.robot.world.config
        assert (built.seed, built.drift, built.line_miss, built.surface) == (7, 0.02, 0.05, "rough")
        assert built.camera == load_camera_profile("webcam"), "the served camera's flaws"
        assert (server.faults.drop_byte, server.faults.reboot) == (0.1, 0.01)
    finally:
        server.close()


@pytest.mark.slow
def test_a_lab_run_through_a_served_twin_that_reboots_and_misses_tape(tmp_path: Path) -> None:
    """`mazelab run --backend real` against `twin serve --reboots 0.03 --line-miss 0.05`:
    the host sees every reboot the server made, takes the time-outs in the cell asked as
    moves made, and the run ends its trials."""
    options = ("--maze", "lab-6x6-6", "--speed", "50", "--camera-port", "0", "--seed", "2",
               "--reboots", "0.03", "--line-miss", "0.05")  # fmt: skip
    with twin_served(*options) as twin:
        assert twin.camera_url is not None
        config = RunConfig(maze="lab-6x6-6", learner="env-dyna", trials=3, seed=2,
                           backend="real", lab=LabSettings(port=twin.device,
                                                           camera=twin.camera_url))  # fmt: skip
        _, summary = start_run(config, tmp_path / "run")
    served = re.search(r"(\d+) reboots", twin.closing)
    assert served is not None, f"the server's last line: {twin.closing!r}"
    assert int(served[1]) >= 2, f"too few reboots to show: {twin.closing!r}"
    assert summary["link"]["reboots"] == int(served[1]), "the host missed a reboot"
    assert len(summary["actions_per_trial"]) == 3
    assert summary["timeouts"] >= 1, "5% missed tape should time a move out"
    assert summary["timeouts_arrived"] == summary["timeouts"], (
        "each time-out ended in the cell asked, as the firmware's to-line limit leaves it"
    )


def _served_lab_run(folder: Path, *faults: str, stream: bool = False) -> ServedTwin:
    """`mazelab run --backend real` (lab-6x6-6, env-dyna, 3 trials, seed 1) into `folder`,
    against `twin serve --speed 50 --camera-port 0 --seed 1 FAULTS`, its camera read by
    snapshot or from its MJPEG `stream`; the server, stopped."""
    options = ("--maze", "lab-6x6-6", "--speed", "50", "--camera-port", "0", "--seed", "1")
    with twin_served(*options, *faults) as twin:
        camera = twin.stream_url if stream else twin.camera_url
        assert camera is not None
        assert main(["run", "--backend", "real", "--port", twin.device, "--camera",
                     camera, "--maze", "lab-6x6-6", "--learner", "env-dyna",
                     "--trials", "3", "--seed", "1", "--out", str(folder)]) == 0  # fmt: skip
    return twin


def _grid_actions() -> list[int]:
    """The grid run's actions per trial in `_served_lab_run`'s setting."""
    from mazelab.simulation.simulate import SimulationConfig, run_one

    grid = SimulationConfig(maze="lab-6x6-6", learners=("env-dyna",), seeds=1, trials=3,
                            preset="lab", first_seed=1)  # fmt: skip
    return run_one(grid, "env-dyna", 1).steps_per_trial


@pytest.mark.slow
def test_a_lab_run_whose_camera_drops_frames_counts_them_and_learns_as_the_grid_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`twin serve --camera-drops 0.1`: every dropped frame is fetched again, the summary
    counts each try made again, and the run takes the grid run's actions."""
    twin = _served_lab_run(tmp_path / "run", "--camera-drops", "0.1")
    assert "camera drops 0.1" in twin.banner, twin.banner
    dropped = re.search(r"camera frames (\d+) served, (\d+) dropped", twin.closing)
    assert dropped is not None, f"the server's last line: {twin.closing!r}"
    assert int(dropped[2]) > 0, f"10% of the frames should drop: {twin.closing!r}"
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["camera"]["grab_retries"] == int(dropped[2]), (
        "each frame the server dropped is a grab tried again"
    )
    out = capsys.readouterr().out
    assert f"camera grabs tried again {dropped[2]}" in out, out
    assert summary["actions_per_trial"] == _grid_actions()


@pytest.mark.slow
def test_a_lab_run_through_a_live_mjpeg_stream_sees_the_robot_where_it_is(tmp_path: Path) -> None:
    """The served camera's stream, read through OpenCV: each look skips the frames the
    stream held while the robot moved (without that, 85 corrections of a robot that was
    right), and the run takes the grid run's actions with no correction."""
    _served_lab_run(tmp_path / "run", stream=True)
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["corrections"] == 0, "a stale frame shows the robot before its move"
    assert summary["actions_per_trial"] == _grid_actions()


@pytest.mark.slow
def test_a_lab_run_through_receivers_that_put_out_noise_learns_as_the_grid_run(
    tmp_path: Path,
) -> None:
    """`twin serve --idle-noise 1`: every byte time a sender is silent, its receiver puts
    out a random byte (no squelch). Both parsers find the frames among the noise: no retry,
    the grid run's actions."""
    twin = _served_lab_run(tmp_path / "run", "--idle-noise", "1")
    assert "idle noise 1" in twin.banner, twin.banner
    noise = re.search(r"noise bytes (\d+) to the host, (\d+) to the robot", twin.closing)
    assert noise is not None, f"the server's last line: {twin.closing!r}"
    assert min(int(noise[1]), int(noise[2])) > 1000, f"too little noise: {twin.closing!r}"
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["link"]["retries"] == 0, f"a frame lost in the noise: {summary['link']}"
    assert summary["actions_per_trial"] == _grid_actions()


@pytest.mark.slow
def test_a_lab_run_whose_radios_hear_themselves_ignores_the_echoes_and_learns_as_the_grid_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`twin serve --echo`: host and robot hear each frame they send; the host counts each
    as an echo, never as an answer, the firmware answers none of its own, and the run takes
    the grid run's actions."""
    twin = _served_lab_run(tmp_path / "run", "--echo")
    assert "echo" in twin.banner, twin.banner
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    out = capsys.readouterr().out
    heard = f"own frames heard back {summary['link']['echoes']} (the radio echoes)"
    assert heard in out, out
    echoed = re.search(r"echoed back (\d+) to the host, (\d+) to the robot", twin.closing)
    served = re.search(r"and (\d+) to the host;", twin.closing)
    assert served is not None, f"the server's last line: {twin.closing!r}"
    assert echoed is not None, f"the server's last line: {twin.closing!r}"
    link = summary["link"]
    assert link["echoes"] == link["frames_sent"], f"each frame sent is heard back: {link}"
    status = len(encode(Frame(make_flags(), 0, MsgType.STATUS, b"")))  # after the counts
    assert int(echoed[1]) == link["bytes_sent"] + status, (
        "the server echoed every byte the host sent, the STATUS at the run's end too"
    )
    assert int(echoed[2]) == int(served[1]), "the robot heard every byte it sent"
    assert summary["actions_per_trial"] == _grid_actions()


def test_a_silent_robot_hears_and_answers_nothing_after_its_time() -> None:
    server = _server(LinkFaults(disconnect_at_s=5.0))
    try:
        server._arrive(b"\x55", 0.0)  # the host's first byte: the count starts
        assert not server.silent
        server.robot.world.clock.advance_s(5.0)
        assert server.silent, "5 s of the robot's time after the first byte"
        server._arrive(b"\xa7\x04", 5.0)
        server._queue(b"\x55\x01", 5.0)
        assert server.air.at_robot(100.0)[0] == b"\x55", "nothing reaches a silent robot"
        assert not server.air.to_host, "and it answers nothing"
    finally:
        server.close()


def test_resume_takes_a_lab_runs_new_port_and_camera_and_refuses_them_for_the_twin(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from mazelab.runs.launch import relocated

    lab = RunConfig(maze="lab-6x6-6", backend="real",
                    lab=LabSettings(port="/dev/ttyUSB0", camera="1"))  # fmt: skip
    moved = relocated(lab, port="/dev/ttyUSB1", camera=None)
    assert (moved.lab.port, moved.lab.camera) == ("/dev/ttyUSB1", "1"), "only what is given"
    assert relocated(lab, port=None, camera=None) is lab
    folder = tmp_path / "twin-run"
    folder.mkdir()
    RunConfig(maze="lab-6x6-6").write(folder / "config.yaml")
    assert main(["run", "--resume", str(folder), "--port", "/dev/ttyUSB1"]) == 2
    err = capsys.readouterr().err
    assert "field '--port': given with --resume of a --backend twin run" in err, err
    assert err.count("\n") == 1, err
    assert main(["run", "--resume", str(folder), "--camera", "0"]) == 2, "device 0 is given too"
    assert "field '--camera': given with --resume" in capsys.readouterr().err


def test_resume_can_ask_the_person_for_help_from_now_on_on_the_real_robot_only(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from mazelab.runs.launch import relocated

    lab = RunConfig(maze="lab-6x6-6", backend="real", lab=LabSettings(port="/dev/ttyUSB0"))
    helped = relocated(lab, port=None, camera=None, ask_for_help=True)
    assert helped.lab == LabSettings(port="/dev/ttyUSB0", ask_for_help=True), helped.lab
    kept = relocated(helped, port="/dev/ttyUSB1", camera=None)
    assert kept.lab.ask_for_help, "a new port forgot that the person is asked"
    folder = tmp_path / "twin-run"
    folder.mkdir()
    RunConfig(maze="lab-6x6-6").write(folder / "config.yaml")
    assert main(["run", "--resume", str(folder), "--ask-for-help"]) == 2
    err = capsys.readouterr().err
    assert "field '--ask-for-help': given with --resume of a --backend twin run" in err, err
    assert err.count("\n") == 1, err


@pytest.mark.slow
def test_a_lab_run_whose_robot_falls_silent_resumes_on_another_port(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The robot stops answering mid-run: the run stops in one line and keeps its folder.
    Resumed against a robot on another port and camera, it ends as the grid run does, and
    the first camera's dropped frames stay counted."""
    folder = tmp_path / "run"
    served = ("--maze", "lab-6x6-6", "--speed", "50", "--camera-port", "0")
    # The robot falls silent after 200 s of its time, 4 s of wall time at 50x: a checkpoint
    # after every step keeps the camera's first drops (its 9th and 12th frames at seed 0)
    # counted however slow the machine.
    with twin_served(*served, "--silent-after", "200", "--camera-drops", "0.1") as first:
        assert first.camera_url is not None
        assert main(["run", "--backend", "real", "--port", first.device, "--camera",
                     first.camera_url, "--maze", "lab-6x6-6", "--learner", "env-dyna",
                     "--trials", "3", "--seed", "1", "--link-retries", "2",
                     "--checkpoint-every", "1", "--out", str(folder)]) == 2  # fmt: skip
    err = capsys.readouterr().err
    assert "robot does not answer" in err, err
    assert f"the run is kept: mazelab run --resume {folder}" in err, err
    assert "fallen silent" in first.closing, first.closing
    with twin_served(*served) as second:
        assert second.camera_url is not None
        assert main(["run", "--resume", str(folder), "--port", second.device,
                     "--camera", second.camera_url]) == 0  # fmt: skip
    summary = json.loads((folder / "summary.json").read_text())
    assert summary["actions_per_trial"] == _grid_actions()
    dropped = re.search(r"(\d+) dropped", first.closing)
    assert dropped is not None, first.closing
    assert 0 < summary["camera"]["grab_retries"] <= int(dropped[1]), (
        f"the first camera's drops up to the last checkpoint are counted: {summary['camera']}"
    )
    assert RunConfig.read(folder / "config.yaml").lab.camera == second.camera_url, (
        "config.yaml should say where the camera is now"
    )
