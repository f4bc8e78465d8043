"""A lab camera that drops a frame now and then: a grab tries again before it gives up, and
the run goes on, counting the tries made again; one that stays down is one line that says how
often it was tried; a URL where nothing answers is refused at once."""

from __future__ import annotations

import logging
from collections.abc import Iterator

import cv2
import numpy as np
import pytest

from hardware.camera import GRAB_TRIES, SnapshotCamera
from mazelab.errors import DeviceError
from twin.camera_server import CameraHttpServer

FRAME = np.full((480, 512), 77, np.uint8)


class _Flaky:
    """The twin's snapshot server (`CameraHttpServer`, which answers 503 when a frame fails)
    serving one fixed frame, failing the requests whose numbers are in `failing`."""

    def __init__(self) -> None:
        self.failing: set[int] = set()
        self.requests = 0
        self._png = cv2.imencode(".png", FRAME)[1].tobytes()
        self.server = CameraHttpServer(self._render)
        self.url = self.server.url
        self.server.start()

    def _render(self, ext: str) -> bytes:
        self.requests += 1
        if self.requests in self.failing:
            raise RuntimeError("camera busy")
        return self._png


@pytest.fixture
def flaky() -> Iterator[_Flaky]:
    server = _Flaky()
    yield server
    server.server.close()


def test_a_dropped_snapshot_is_fetched_again(
    flaky: _Flaky, caplog: pytest.LogCaptureFixture
) -> None:
    camera = SnapshotCamera(flaky.url)  # request 1: the check at start-up
    flaky.failing = {2, 4, 5}
    with caplog.at_level(logging.INFO, logger="hardware.camera"):
        assert np.array_equal(camera.grab(), FRAME), "request 2 failed, request 3 gave it"
        assert np.array_equal(camera.grab(), FRAME), "requests 4 and 5 failed, 6 gave it"
    assert flaky.requests == 6
    assert camera.grab_retries == 3, "requests 2, 4 and 5 were tried again"
    levels = [r.levelno for r in caplog.records if "trying again" in r.getMessage()]
    assert levels == [logging.WARNING, logging.INFO, logging.INFO], (
        "the first retry is a warning, the rest are counted quietly"
    )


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


def test_a_dropped_frame_at_start_up_is_fetched_again(flaky: _Flaky) -> None:
    flaky.failing = {1}
    camera = SnapshotCamera(flaky.url)
    assert flaky.requests == 2, "the server answered 503 once: a dropped frame, tried again"
    assert camera.grab_retries == 1


def test_a_url_where_nothing_answers_is_refused_at_once(
    flaky: _Flaky, monkeypatch: pytest.MonkeyPatch
) -> None:
    pauses: list[float] = []
    monkeypatch.setattr("hardware.camera.time.sleep", pauses.append)
    url = flaky.url
    flaky.server.close()  # nothing listens on its port now
    with pytest.raises(DeviceError, match="does not answer") as refused:
        SnapshotCamera(url)
    assert "tries" not in str(refused.value), str(refused.value)
    assert pauses == [], "a wrong URL is refused on its first request, with no pause"
