"""The pyserial link: URL handlers, real ptys through `mazelab twin serve`, clear errors."""

from __future__ import annotations

import os
import shutil
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from hardware.serial_link import SerialLink
from mazelab.cli.main import main
from mazelab.directions import Direction
from mazelab.errors import DeviceError, LinkDown
from mazelab.link.client import RetryPolicy, RobotClient
from mazelab.link.frames import Frame, MsgType, encode, make_flags
from mazelab.link.parser import FrameParser
from mazelab.link.results import MoveOutcome
from tests.hardware.serving import twin_served


def test_loop_url_round_trips_bytes() -> None:
    link = SerialLink("loop://", 300)
    try:
        frame = encode(Frame(make_flags(), 9, MsgType.SENSE, b""))
        link.write(frame)
        got = b""
        deadline = time.monotonic() + 2
        while len(got) < len(frame) and time.monotonic() < deadline:
            got += link.read(0.2)
        assert FrameParser().feed(got) == [Frame(0, 9, MsgType.SENSE, b"")]
    finally:
        link.close()


def test_read_waits_for_size_bytes_on_a_pty() -> None:
    main_fd, robot_fd = os.openpty()
    link = SerialLink(os.ttyname(robot_fd), 300)
    try:
        os.write(main_fd, b"abc")
        assert link.read(1.0, 3) == b"abc"
        os.write(main_fd, b"de")
        started = time.monotonic()
        assert link.read(0.3, 5) == b"de", "fewer than size: what came by the timeout"
        assert time.monotonic() - started >= 0.25
    finally:
        link.close()
        os.close(main_fd)
        os.close(robot_fd)


def test_missing_port_is_one_clear_line() -> None:
    with pytest.raises(
        DeviceError, match=r"field '--port': serial port /dev/ttyNOPE0 does not exist"
    ):
        SerialLink("/dev/ttyNOPE0")


def test_busy_port_is_named(served: str) -> None:
    first = SerialLink(served)
    try:
        with pytest.raises(DeviceError, match="is busy"):
            SerialLink(served)
    finally:
        first.close()


NOBODY = 65534


def _open_as(uid: int, path: str) -> str:
    """Open `path` with SerialLink in a forked child running as `uid`; the error it raised."""
    read_fd, write_fd = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: drop root, try, report, leave without cleanup handlers
        message = "opened"
        try:
            os.setgid(uid)
            os.setuid(uid)
            SerialLink(path).close()
        except Exception as exc:
            message = f"{type(exc).__name__}: {exc}"
        os.write(write_fd, message.encode())
        os._exit(0)
    os.close(write_fd)
    with os.fdopen(read_fd) as pipe:
        message = pipe.read()
    os.waitpid(pid, 0)
    return message


def test_no_permission_is_named() -> None:
    """As an unprivileged user (root drops to nobody in a child, so CI checks it too)."""
    folder = Path(tempfile.mkdtemp(dir="/tmp"))
    try:
        folder.chmod(0o755)
        path = folder / "locked"
        path.write_text("")
        path.chmod(0)
        if os.geteuid() == 0:
            message = _open_as(NOBODY, str(path))
        else:
            try:
                SerialLink(str(path))
                message = "opened"
            except DeviceError as exc:
                message = f"DeviceError: {exc}"
        assert message.startswith("DeviceError"), message
        assert "no permission" in message, message
    finally:
        shutil.rmtree(folder)


def test_silent_loopback_raises_link_down_quickly_and_says_the_port_echoes() -> None:
    link = SerialLink("loop://", 300)
    try:
        client = RobotClient(link, RetryPolicy(retries=1))
        with pytest.raises(LinkDown, match="robot does not answer") as raised:
            client.hello()
        assert "came back as the host's own frame: the port echoes" in str(raised.value)
        assert client.stats.echoes == client.stats.frames_sent == 2, client.stats
        assert client.stats.stale_replies == 0, "an echo is no reply to an earlier request"
    finally:
        link.close()


@pytest.fixture
def served() -> Iterator[str]:
    """`mazelab twin serve --pty` in a subprocess; yields its device path."""
    with twin_served("--maze", "lab-6x6-6", "--speed", "20", "--noise-scale", "0") as twin:
        yield twin.device


@pytest.mark.slow
def test_real_serial_path_to_the_served_twin(served: str) -> None:
    link = SerialLink(served, 300)
    try:
        client = RobotClient(link)
        hello = client.hello()
        assert hello.firmware == "mazefw-c8-T", "the twin runs the C firmware core"
        assert client.sense().blocked() == (False, False, True, True)
        assert client.move(Direction.N).outcome is MoveOutcome.MOVED
        assert client.move(Direction.W).outcome is MoveOutcome.BLOCKED
        assert client.stats.crc_errors == 0
    finally:
        link.close()


@pytest.mark.slow
def test_robot_cli_against_the_served_twin(served: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robot", "--port", served, "move", "N"]) == 0
    out = capsys.readouterr().out
    assert "firmware mazefw-c8-T" in out
    assert "move N: MOVED" in out
    assert "retries" in out
    assert main(["robot", "--port", served, "status"]) == 0
    out = capsys.readouterr().out
    assert "moves since boot 1, servo trim" in out, f"STATUS through the pty: {out}"


@pytest.mark.slow
def test_robot_cli_sets_reads_and_forgets_the_trim_of_the_served_twin(
    served: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["robot", "--port", served, "trim", "24"]) == 0
    assert "set: servo trim 2.4% (the left servo slowed)" in capsys.readouterr().out
    assert main(["robot", "--port", served, "trim"]) == 0
    assert "\nservo trim 2.4% (the left servo slowed)\n" in capsys.readouterr().out
    assert main(["robot", "--port", served, "trim", "-60"]) == 0
    assert "set: servo trim 6.0% (the right servo slowed)" in capsys.readouterr().out
    assert main(["robot", "--port", served, "trim", "0"]) == 0
    assert "set: servo trim 0\n" in capsys.readouterr().out


@pytest.mark.parametrize("value", ["61", "-61", "two"])
def test_robot_cli_refuses_a_trim_past_the_limit_before_the_port_opens(
    value: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["robot", "--port", "/dev/ttyNOPE0", "trim", value]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    assert "field 'trim'" in err, err
    assert "(allowed: an integer from -60 to 60)" in err, err


def test_robot_cli_without_an_answer_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robot", "--port", "/dev/ttyNOPE0", "hello"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "does not exist" in err


def test_robot_cli_when_nothing_answers_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    """loop:// hears only its own requests: a robot that does not answer."""
    assert main(["robot", "--port", "loop://", "--baud", "9600", "--retries", "1", "hello"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "robot does not answer" in err


def test_the_pty_server_charges_airtime_to_the_robot_too() -> None:
    """Host bytes reach the served twin one airtime apart, queued behind earlier ones."""
    from mazelab.link.frames import airtime_s
    from mazelab.maze.io import load_maze
    from twin.pty_server import PtyServer

    server = PtyServer(load_maze("lab-6x6-6"), baud=300)
    try:
        byte_s = airtime_s(1, 300)
        server._arrive(b"\x55\xa7\x04", 1.0)
        server._arrive(b"\x00", 1.0)  # sent while the first three are still on the air
        got, last, _ = server.air.at_robot(1.0 + 2.5 * byte_s)
        assert got == b"\x55\xa7", "only two bytes have arrived after 2.5 byte times"
        assert last == pytest.approx(1.0 + 2 * byte_s)
        got, last, _ = server.air.at_robot(1.0 + 10 * byte_s)
        assert got == b"\x04\x00"
        assert last == pytest.approx(1.0 + 4 * byte_s), "the fourth byte waits for the third"
    finally:
        server.close()


def test_a_robot_speaking_another_protocol_is_refused_in_one_line() -> None:
    """A robot on a pty that answers HELLO with protocol 2: the client refuses it, naming
    both versions and the firmware, and sends nothing after the HELLO."""
    import threading

    from mazelab.errors import ProtocolError
    from mazelab.link.frames import PROTOCOL_VERSION, SOURCE_ROBOT
    from mazelab.link.messages import HelloReply, encode_hello_reply

    main_fd, robot_fd = os.openpty()
    link = SerialLink(os.ttyname(robot_fd), 300)
    requests: list[Frame] = []

    def robot() -> None:
        parser = FrameParser()
        while not requests:
            requests.extend(parser.feed(os.read(main_fd, 64)))
        reply = HelloReply(PROTOCOL_VERSION + 1, 0x1234, "future")
        flags = make_flags(ack=True, source=SOURCE_ROBOT)
        os.write(
            main_fd, encode(Frame(flags, requests[0].seq, MsgType.HELLO, encode_hello_reply(reply)))
        )

    thread = threading.Thread(target=robot, daemon=True)
    thread.start()
    try:
        with pytest.raises(ProtocolError) as refused:
            RobotClient(link).hello()
        thread.join(2.0)
    finally:
        link.close()
        os.close(main_fd)
        os.close(robot_fd)
    text = str(refused.value)
    expected = f"robot speaks protocol {PROTOCOL_VERSION + 1}, this host {PROTOCOL_VERSION}"
    assert text == f"{expected} (firmware future)", text
    assert [f.type for f in requests] == [MsgType.HELLO], f"sent {requests}"


@pytest.mark.slow
def test_robot_ping_counts_a_lossy_radio_as_the_server_loses_it(
    capsys: pytest.CaptureFixture[str],
) -> None:
    options = ("--maze", "lab-6x6-6", "--speed", "20", "--byte-loss", "0.06", "--seed", "4")
    with twin_served(*options) as twin:
        assert main(["robot", "--port", twin.device, "--retries", "8", "ping", "15"]) == 0
    out = capsys.readouterr().out
    assert "ping: 15 of 15 SENSE exchanges answered" in out, out
    lost = int(twin.closing.split(";")[1].split()[0])  # "...; 27 lost on the air, ..."
    assert lost > 0, f"the server lost nothing: {twin.closing}"
    counted = out.split("counted: ")[1].splitlines()[0]
    repaired = int(counted.split("repaired ")[1].split(",")[0])
    retries = int(counted.split("retries ")[1].split(",")[0])
    assert repaired + retries > 0, f"{lost} bytes lost, none repaired or retried: {counted}"


@pytest.mark.slow
def test_robot_cli_aligns_the_served_twin_through_the_pty(
    served: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """ALIGN over the real serial path: on the start cell, square already, the robot turns a
    full turn and stops square, facing the way it believed; an ALIGN is no move."""
    assert main(["robot", "--port", served, "align"]) == 0
    out = capsys.readouterr().out
    assert "align: SQUARED in " in out, out
    assert ", heading N, IR detected " in out, f"it should face N again: {out}"
    assert main(["robot", "--port", served, "status"]) == 0
    assert "moves since boot 0," in capsys.readouterr().out, "an ALIGN is counted as no move"
