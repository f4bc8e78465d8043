"""The view's server on a real HTTP stack (Starlette's TestClient): read-only, the run folder's
files only, events that end with the run."""

from __future__ import annotations

import asyncio
import json
import os
import socket
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from starlette.testclient import TestClient

from mazelab.cli.main import main
from mazelab.errors import ConfigError
from mazelab.view.live import LiveFeed
from mazelab.view.server import ViewSource, bind, make_app
from mazelab.view.server import _event_stream as _stream
from tests.mazelab.view.conftest import RECORDS


@pytest.fixture
def client(finished_folder: tuple[Path, np.ndarray]) -> TestClient:
    return TestClient(make_app(ViewSource(finished_folder[0])))


def _events(text: str) -> list[tuple[str, dict[str, Any]]]:
    out = []
    for block in text.strip().split("\n\n"):
        lines = dict(line.split(": ", 1) for line in block.splitlines())
        out.append((lines["event"], json.loads(lines["data"])))
    return out


def test_the_page_and_its_scripts_are_served_from_the_package(client: TestClient) -> None:
    page = client.get("/")
    assert page.status_code == 200
    assert "view.js" in page.text
    for name, kind in (("view.js", "javascript"), ("view.css", "css")):
        response = client.get(f"/static/{name}")
        assert response.status_code == 200
        assert kind in response.headers["content-type"]
    assert "http" not in client.get("/static/view.js").text.replace(
        "http://www.w3.org/2000/svg", ""
    ), "the page fetches nothing from the internet"
    assert client.get("/static/../server.py").status_code == 404


@pytest.mark.parametrize(
    "path",
    [
        "/files/../config.yaml",
        "/files/%2e%2e/run/config.yaml",
        "/files/..%2fconfig.yaml",
        "/files//etc/passwd",
        "/files/%2Fetc%2Fpasswd",
        "/files/sub/../../run/config.yaml",
        "/files/",
        "/files/missing.json",
    ],
)
def test_paths_outside_the_run_folder_or_missing_get_404(client: TestClient, path: str) -> None:
    assert client.get(path).status_code == 404, path


def test_the_run_folders_own_files_are_served(client: TestClient) -> None:
    response = client.get("/files/summary.json")
    assert response.status_code == 200
    assert response.json()["total_actions"] == 2


def test_nothing_can_be_posted(client: TestClient) -> None:
    for path in ("/", "/api/snapshot", "/api/events", "/files/summary.json"):
        assert client.post(path).status_code == 405, path


def test_events_carry_every_record_then_end(client: TestClient) -> None:
    response = client.get("/api/events?offset=0")
    events = _events(response.text)
    kinds = [kind for kind, _ in events]
    assert kinds[0] == "records", kinds
    assert kinds[-1] == "end", kinds
    records = [r for kind, data in events if kind == "records" for r in data["records"]]
    assert records == RECORDS
    assert "learner" in kinds
    assert "status" in kinds
    status = next(data for kind, data in events if kind == "status")
    assert status["status"] == "finished"


def test_a_replay_has_no_frame_and_says_so(client: TestClient) -> None:
    response = client.get("/api/frame.jpg")
    assert response.status_code == 404
    assert "frames are shown live only" in response.text


def test_a_live_frame_is_a_jpeg(finished_folder: tuple[Path, np.ndarray]) -> None:
    feed = LiveFeed()
    feed.publish_frame(np.full((48, 64), 30, dtype=np.uint8))
    client = TestClient(make_app(ViewSource(finished_folder[0], feed)))
    response = client.get("/api/frame.jpg")
    assert response.status_code == 200
    assert response.content[:2] == b"\xff\xd8"
    assert client.get("/api/snapshot").json()["frame"] == 1


def test_a_taken_port_is_one_line_naming_the_option() -> None:
    taken = socket.socket()
    taken.bind(("127.0.0.1", 0))
    taken.listen(1)
    port = taken.getsockname()[1]
    try:
        with pytest.raises(ConfigError, match=f"--view-port.*127.0.0.1:{port}") as info:
            bind("127.0.0.1", port)
        assert "\n" not in str(info.value)
    finally:
        taken.close()


def test_mazelab_view_on_a_taken_port_names_its_own_option(
    finished_folder: tuple[Path, np.ndarray], capsys: pytest.CaptureFixture[str]
) -> None:
    """`mazelab view` takes `--port` (`run` takes `--view-port`): the refusal names it."""
    with socket.create_server(("127.0.0.1", 0)) as taken:
        port = taken.getsockname()[1]
        assert main(["view", str(finished_folder[0]), "--port", str(port)]) == 2
    err = capsys.readouterr().err
    assert f"field '--port': cannot serve on 127.0.0.1:{port}" in err, err
    assert err.count("\n") == 1, err


class _EndsSoonAfterAFrame(ViewSource):
    """The finished folder, as a live run reports it, a poll at a time: running on frame 1,
    on frame 2, then — well within FRAME_EVERY_S of frame 2 — finished on frame 3."""

    def __init__(self, folder: Path) -> None:
        super().__init__(folder)
        self.calls = 0

    def status(self) -> dict[str, Any]:
        self.calls = min(self.calls + 1, 3)
        return {"status": "finished" if self.calls == 3 else "running", "reason": "",
                "live": True, "frame": self.calls}  # fmt: skip


def test_the_last_status_carries_the_last_frame(finished_folder: tuple[Path, np.ndarray]) -> None:
    # a new frame is sent at most once a FRAME_EVERY_S; the run's last must not be held back
    async def collect() -> list[tuple[str, dict[str, Any]]]:
        async def never() -> bool:
            return False

        stream = _stream(_EndsSoonAfterAFrame(finished_folder[0]), 0, never)
        return _events("".join([event async for event in stream]))

    statuses = [data for kind, data in asyncio.run(collect()) if kind == "status"]
    assert statuses[-1]["status"] == "finished", statuses
    assert statuses[-1]["frame"] == 3, f"the page is left on frame {statuses[-1]['frame']}"


@pytest.mark.slow  # a spawned server takes seconds to start
@pytest.mark.skipif(not hasattr(os, "nice"), reason="no process priorities here")
def test_the_view_server_yields_the_cpu_to_the_run(tmp_path: Path) -> None:
    from mazelab.view.process import NICENESS, ViewProcess

    mine = os.getpriority(os.PRIO_PROCESS, 0)
    server = ViewProcess(tmp_path / "run", bind("127.0.0.1", 0)).start()
    try:
        pid = server._process.pid
        assert pid is not None
        deadline = time.monotonic() + 30
        while os.getpriority(os.PRIO_PROCESS, pid) == mine and time.monotonic() < deadline:
            time.sleep(0.05)  # the spawned child sets it as it starts
        niceness = os.getpriority(os.PRIO_PROCESS, pid)
    finally:
        server.stop()
    assert niceness == min(19, mine + NICENESS), f"the server runs at {niceness}, the run {mine}"
