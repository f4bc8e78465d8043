"""A live camera's stream holds the frames nobody read: a look at it skips them and takes a
frame filmed after the look began, never one from before the robot's move. The stream is
the twin's camera server's MJPEG stream (what a lab's IP camera or mjpg-streamer sends),
read through OpenCV as a lab run reads it."""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator
from pathlib import Path

import cv2
import numpy as np
import pytest

from hardware.camera import OpenCVCamera, is_live
from twin.camera_server import STREAM_FPS, CameraHttpServer

BITS = 16  # a frame's number, as 16 black or white blocks (JPEG keeps them apart)
PAUSE_S = 1.0  # a move's time without a look: the stream holds STREAM_FPS frames a second


def numbered(n: int) -> np.ndarray:
    """A 512 × 480 frame showing `n` in blocks: 8 columns of 64 px, 2 rows of 240 px."""
    frame = np.zeros((480, 512), np.uint8)
    for bit in range(BITS):
        if n >> bit & 1:
            row, col = divmod(bit, 8)
            frame[240 * row : 240 * (row + 1), 64 * col : 64 * (col + 1)] = 255
    return frame


def number_of(frame: np.ndarray) -> int:
    """Inverse of `numbered`, from a gray or colour frame."""
    gray = frame if frame.ndim == 2 else cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY)
    blocks = gray.reshape(2, 240, 8, 64).mean(axis=(1, 3)).flatten()
    return sum(1 << bit for bit in range(BITS) if blocks[bit] > 128)


class _Counting:
    """A camera server whose frames carry their number; `rendered_at[n]` is when frame n
    was rendered [time.monotonic() s]."""

    def __init__(self) -> None:
        self.rendered_at: list[float] = []
        self._lock = threading.Lock()
        self.server = CameraHttpServer(self._render)
        self.server.start()

    def _render(self, ext: str) -> bytes:
        with self._lock:
            n = len(self.rendered_at)
            self.rendered_at.append(time.monotonic())
        return cv2.imencode(ext, numbered(n))[1].tobytes()


@pytest.fixture
def counting() -> Iterator[_Counting]:
    served = _Counting()
    yield served
    served.server.close()


def test_a_look_at_a_live_stream_takes_a_frame_filmed_after_it_began(
    counting: _Counting,
) -> None:
    camera = OpenCVCamera(counting.server.stream_url)
    try:
        assert camera.live, "a stream URL films now"
        camera.grab()
        for _ in range(2):
            time.sleep(PAUSE_S)  # the robot moves; nobody looks
            began = time.monotonic()
            n = number_of(camera.grab())
            assert counting.rendered_at[n] >= began, (
                f"frame {n} was filmed {began - counting.rendered_at[n]:.2f} s before the look"
            )
        assert camera.stale_frames >= STREAM_FPS * PAUSE_S / 2, (
            f"only {camera.stale_frames} held frames skipped over two pauses"
        )
    finally:
        camera.close()


def test_the_stream_holds_stale_frames_a_plain_read_would_take(counting: _Counting) -> None:
    """What the skipping is for: OpenCV's own read, after a pause, returns a frame filmed
    before the pause ended (its stream and socket buffers hold them)."""
    capture = cv2.VideoCapture(counting.server.stream_url)
    try:
        assert capture.read()[0], "the stream opens"
        time.sleep(PAUSE_S)
        began = time.monotonic()
        ok, frame = capture.read()
        assert ok
        n = number_of(frame)
        assert counting.rendered_at[n] < began - PAUSE_S / 2, (
            f"frame {n}, filmed {began - counting.rendered_at[n]:.2f} s before the read: the "
            "stream held no stale frames"
        )
    finally:
        capture.release()


def test_a_video_file_is_read_frame_after_frame(tmp_path: Path) -> None:
    path = tmp_path / "numbered.avi"
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter.fourcc(*"MJPG"), 5.0, (512, 480), False)
    for n in range(4):
        writer.write(numbered(n))
    writer.release()
    camera = OpenCVCamera(str(path))
    try:
        assert not camera.live, "a recorded file"
        assert [number_of(camera.grab()) for _ in range(4)] == [0, 1, 2, 3]
        assert camera.stale_frames == 0
    finally:
        camera.close()


@pytest.mark.parametrize(
    ("source", "live"),
    [(0, True), ("rtsp://cam/1", True), ("HTTP://cam/video.mjpg", True),
     ("runs/lab.mp4", False), ("/data/lab.avi", False)],
)  # fmt: skip
def test_what_films_now(source: int | str, live: bool) -> None:
    assert is_live(source) is live


def test_the_camera_server_names_its_two_paths(counting: _Counting) -> None:
    import urllib.error
    import urllib.request

    base = counting.server.url.rsplit("/", 1)[0]
    with pytest.raises(urllib.error.HTTPError, match="404") as refused:
        urllib.request.urlopen(base + "/video", timeout=5)
    refused.value.close()
    assert counting.server.stream_url == base + "/stream.mjpg"


def test_a_live_source_whose_grabs_never_wait_gives_its_latest_frame_and_one_warning(
    tmp_path: Path, caplog: pytest.LogCaptureFixture, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Some drivers hand out their newest frame at once, every time: the skipping stops
    after DRAIN_LIMIT_S with the latest frame, and says so once (a video file read as a
    live source stands in: its grabs never wait; the limit cut to 0.05 s, so that the
    file lasts)."""
    import logging

    limit_s = 0.05
    monkeypatch.setattr("hardware.camera.DRAIN_LIMIT_S", limit_s)
    path = tmp_path / "long.avi"
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter.fourcc(*"MJPG"), 30.0, (64, 48), False)
    for n in range(20_000):
        writer.write(np.full((48, 64), n % 256, np.uint8))
    writer.release()
    camera = OpenCVCamera(str(path))
    camera.live = True
    try:
        with caplog.at_level(logging.INFO, logger="hardware.camera"):
            began = time.monotonic()
            camera.grab()
            camera.grab()
            took_s = time.monotonic() - began
        levels = [r.levelno for r in caplog.records if "no grab waited" in r.getMessage()]
        assert levels == [logging.WARNING, logging.INFO], "one warning, then quietly"
        assert took_s < 1.0, f"two looks took {took_s:.2f} s"
        assert camera.stale_frames > 10, "the frames before the latest were skipped"
    finally:
        camera.close()
