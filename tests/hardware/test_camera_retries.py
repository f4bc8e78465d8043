"""A lab camera that drops a frame now and then: a grab tries again before it gives up, and
the run goes on; one that stays down is one line that says how often it was tried."""

from __future__ import annotations

import threading
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import cv2
import numpy as np
import pytest

from hardware.camera import GRAB_TRIES, SnapshotCamera
from mazelab.errors import DeviceError

FRAME = np.full((480, 512), 77, np.uint8)


class _Flaky:
    """An HTTP snapshot server that fails the requests whose numbers are in `failing`."""

    def __init__(self) -> None:
        self.failing: set[int] = set()
        self.requests = 0
        png = cv2.imencode(".png", FRAME)[1].tobytes()
        flaky = self

        class Handler(BaseHTTPRequestHandler):
            def do_GET(self) -> None:
                flaky.requests += 1
                if flaky.requests in flaky.failing:
                    self.send_error(503, "camera busy")
                    return
                self.send_response(200)
                self.send_header("Content-Type", "image/png")
                self.send_header("Content-Length", str(len(png)))
                self.end_headers()
                self.wfile.write(png)

            def log_message(self, *args: object) -> None:
                """Quiet."""

        self.server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.url = f"http://127.0.0.1:{self.server.server_address[1]}/frame.png"
        threading.Thread(target=self.server.serve_forever, daemon=True).start()


@pytest.fixture
def flaky() -> Iterator[_Flaky]:
    server = _Flaky()
    yield server
    server.server.shutdown()
    server.server.server_close()


def test_a_dropped_snapshot_is_fetched_again(flaky: _Flaky) -> None:
    camera = SnapshotCamera(flaky.url)  # request 1: the check at start-up
    flaky.failing = {2, 4, 5}
    assert np.array_equal(camera.grab(), FRAME), "request 2 failed, request 3 gave the frame"
    assert np.array_equal(camera.grab(), FRAME), "requests 4 and 5 failed, request 6 gave it"
    assert flaky.requests == 6


def test_a_camera_that_stays_down_is_one_line_saying_how_often_it_was_tried(
    flaky: _Flaky,
) -> None:
    camera = SnapshotCamera(flaky.url)
    flaky.failing = set(range(2, 2 + GRAB_TRIES))
    with pytest.raises(DeviceError) as refused:
        camera.grab()
    message = str(refused.value)
    assert message.startswith("field '--camera': snapshot URL"), message
    assert message.endswith(f"({GRAB_TRIES} tries)"), message
    assert "\n" not in message
    assert flaky.requests == 1 + GRAB_TRIES, "it tried GRAB_TRIES times, no more"


def test_a_camera_that_does_not_answer_at_start_up_is_refused_at_once(flaky: _Flaky) -> None:
    flaky.failing = {1}
    with pytest.raises(DeviceError, match="does not answer"):
        SnapshotCamera(flaky.url)
    assert flaky.requests == 1, "a wrong URL is refused on its first request"
