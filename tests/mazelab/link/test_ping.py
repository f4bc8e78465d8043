"""The link check: SENSE exchanges timed on the link's clock against their bytes' airtime,
and what the client counted on the way — clean, lossy, and a link that goes down."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

from mazelab.cli.main import main
from mazelab.link.client import RetryPolicy, RobotClient
from mazelab.link.frames import MsgType, airtime_s
from mazelab.link.ping import exchange_bytes, ping, ping_lines
from mazelab.maze.io import load_maze
from twin.link_factory import TwinRobot, twin_robot
from twin.sim_link import LinkFaults
from twin.world import TwinConfig

MakeRobot = Callable[..., TwinRobot]


@pytest.fixture
def make_robot() -> Iterator[MakeRobot]:
    """Twin robots behind the in-process link, with the faults given; closed afterwards."""
    robots: list[TwinRobot] = []

    def make(faults: LinkFaults | None = None) -> TwinRobot:
        robots.append(twin_robot(load_maze("lab-6x6-6"), TwinConfig(seed=2), faults=faults))
        return robots[-1]

    yield make
    for robot in robots:
        robot.close()


def test_a_sense_exchange_is_25_bytes_on_the_air() -> None:
    assert exchange_bytes(MsgType.SENSE) == 8 + 17, "docs/protocol.md: SENSE is 8 + 17 bytes"


def test_a_clean_link_answers_every_ping_in_about_its_airtime(make_robot: MakeRobot) -> None:
    robot = make_robot()
    client = RobotClient(robot.link)
    client.hello()
    report = ping(client, 12)
    clean = airtime_s(25, 300)
    assert report.answered == 12 and report.retried == 0, report  # noqa: PT018
    assert report.clean_s == pytest.approx(clean)
    for trip in report.round_trips_s:  # the bytes' airtime, and no more than a gap's wait
        assert clean - 1e-9 <= trip <= clean + 0.2, f"a clean SENSE took {trip:.3f} s"
    assert all(n == 0 for n in report.counts.values()), report.counts
    assert ping_lines(report)[0] == "ping: 12 of 12 SENSE exchanges answered, 0 after a retry"


def test_a_lossy_link_shows_its_losses_as_repairs_and_retries(make_robot: MakeRobot) -> None:
    robot = make_robot(LinkFaults(drop_byte=0.08))
    client = RobotClient(robot.link, RetryPolicy(retries=20))
    client.hello()
    dropped = robot.link.counters.dropped
    report = ping(client, 40)
    lost = robot.link.counters.dropped - dropped
    assert report.answered == 40, report
    assert lost > 0, "the link lost no byte: the test shows nothing"
    assert report.counts["repaired"] + report.counts["retries"] > 0, report.counts
    assert report.retried <= report.counts["retries"], report
    slow = [t for t in report.round_trips_s if t > report.clean_s + 0.2]
    assert len(slow) >= report.retried, "an exchange that was retried took no longer"


def test_a_link_that_goes_down_is_reported_with_the_answers_before(make_robot: MakeRobot) -> None:
    robot = make_robot(LinkFaults(disconnect_at_s=6.0))
    client = RobotClient(robot.link, RetryPolicy(retries=1))
    client.hello()
    report = ping(client, 20)
    assert 0 < report.answered < 20, report
    assert report.down is not None and "robot does not answer" in report.down, report  # noqa: PT018
    assert ping_lines(report)[-1].startswith("  the link went down: robot does not answer")


def test_a_bad_count_is_one_line_before_the_port_is_opened(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    port = str(tmp_path / "no-such-port")
    assert main(["robot", "--port", port, "ping", "0"]) == 2
    err = capsys.readouterr().err.strip()
    assert "field 'ping'" in err and "no-such-port" not in err, err  # noqa: PT018
