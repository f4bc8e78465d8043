"""The lab's overhead camera through OpenCV: device index, URL or video file, 8-bit gray."""

from __future__ import annotations

import logging
import time
import urllib.error
import urllib.request
from collections.abc import Callable
from pathlib import Path

import cv2
import numpy as np

from mazelab.errors import DeviceError
from mazelab.vision.camera import quiet_opencv

log = logging.getLogger(__name__)
FRAME_SIZE = (512, 480)  # the paper's 512 × 480 frames
GRAB_TRIES = 3  # a lab camera drops a frame now and then: tries before a grab gives up
GRAB_PAUSE_S = 0.1  # before the second try; twice that before the third
LIVE_PREFIXES = ("http://", "https://", "rtsp://", "rtmp://", "udp://", "tcp://")
ASSUMED_FPS = 30.0  # a live source that does not say its frame rate
DRAIN_LIMIT_S = 0.5  # a look skips a live source's buffered frames for at most this long


class NoFrame(DeviceError):
    """The camera answered, but without a frame (a dropped frame, an HTTP error status)."""


class RetriedGrab:
    """`read()`, tried again after a short pause when it fails, GRAB_TRIES times in all (a
    dropped frame, an HTTP request that timed out); the last failure says how many.
    `retries` counts the tries made again, over all calls."""

    def __init__(self, read: Callable[[], np.ndarray]) -> None:
        self.read = read
        self.retries = 0

    def __call__(self, retry_on: type[DeviceError] = DeviceError) -> np.ndarray:
        """The frame; failures of kind `retry_on` are tried again (others end it at once)."""
        for attempt in range(1, GRAB_TRIES):
            try:
                return self.read()
            except retry_on as exc:
                if self.retries == 0:  # once: a run's summary counts them all
                    log.warning("%s; trying again (the camera's further retries are logged "
                                "with -v and counted in the run's summary)", exc)  # fmt: skip
                else:
                    log.info("%s; trying again", exc)
                self.retries += 1
                time.sleep(GRAB_PAUSE_S * attempt)
        try:
            return self.read()
        except DeviceError as exc:
            raise DeviceError(f"{exc} ({GRAB_TRIES} tries)") from None


def is_live(source: int | str) -> bool:
    """Whether `source` films now (a device index, a stream URL), not a recorded file."""
    return isinstance(source, int) or source.lower().startswith(LIVE_PREFIXES)


class OpenCVCamera:
    """`cv2.VideoCapture` as a Camera; frames converted to gray and scaled to 512 × 480.

    A live source (a device, a stream URL) keeps filming between looks, and the driver or
    the stream holds the frames nobody read: the next `read()` would return one taken
    seconds before, the robot still where it was before its move. So a look at a live
    source skips the frames held (`stale_frames` counts them): it grabs until a grab has to
    wait for its frame, half a frame interval or more, and that frame is the look's. A
    video file's frames are read one after another.
    """

    def __init__(self, source: int | str, size: tuple[int, int] = FRAME_SIZE) -> None:
        self.source = source
        self.size = size
        with quiet_opencv():
            self._capture = cv2.VideoCapture(source)
        if not self._capture.isOpened():
            self._capture.release()
            kind = "camera" if isinstance(source, int) else "video source"
            raise DeviceError(
                f"field '--camera': {kind} {source!r} does not open "
                "(allowed: a device index such as 0, a stream URL or a video file)"
            )
        self._grab = RetriedGrab(self._read)
        self.live = is_live(source)
        fps = float(self._capture.get(cv2.CAP_PROP_FPS) or 0.0)
        self.fresh_wait_s = 0.5 / (fps if 0.0 < fps < 1000.0 else ASSUMED_FPS)
        self.stale_frames = 0
        self._warned_never_waits = False  # the first such look is a warning, the rest info

    @property
    def grab_retries(self) -> int:
        """Grabs tried again so far (a frame the device dropped)."""
        return self._grab.retries

    def grab(self) -> np.ndarray:
        """The next frame as uint8 gray at `size`; DeviceError when none can be read in
        GRAB_TRIES tries."""
        return self._grab()

    def _read(self) -> np.ndarray:
        if self.live:
            ok = self._grab_fresh()
            ok, frame = self._capture.retrieve() if ok else (False, None)
        else:
            ok, frame = self._capture.read()
        if not ok or frame is None:
            raise DeviceError(f"field '--camera': no frame could be read from {self.source!r}")
        gray = frame if frame.ndim == 2 else cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY)
        if (gray.shape[1], gray.shape[0]) != self.size:
            gray = cv2.resize(gray, self.size, interpolation=cv2.INTER_AREA)
        out: np.ndarray = gray.astype(np.uint8)
        return out

    def _grab_fresh(self) -> bool:
        """Grab past the frames the source holds until one has to be waited for (a frame
        taken after the look began); False when a grab fails."""
        deadline = time.perf_counter() + DRAIN_LIMIT_S
        while True:
            started = time.perf_counter()
            if not self._capture.grab():
                return False
            waited = time.perf_counter() - started
            if waited >= self.fresh_wait_s:
                return True
            if started > deadline:  # its grabs never wait: take the latest
                level = logging.INFO if self._warned_never_waits else logging.WARNING
                log.log(level, "camera %r: no grab waited for a frame in %.1f s; the frame "
                        "may be stale", self.source, DRAIN_LIMIT_S)  # fmt: skip
                self._warned_never_waits = True
                return True
            self.stale_frames += 1

    def close(self) -> None:
        """Release the device."""
        self._capture.release()


def parse_camera(text: str) -> int | str:
    """'0' → device 0; anything else is a URL or a file path."""
    return int(text) if text.isdigit() else text


SNAPSHOT_PREFIX = "snapshot:"


class SnapshotCamera:
    """A camera's still-image URL (`snapshot:http://host/frame.png`): one fresh frame per
    `grab`, fetched over HTTP and decoded with OpenCV (what many IP cameras offer, and what
    `mazelab twin serve --camera-port` serves)."""

    def __init__(self, url: str, size: tuple[int, int] = FRAME_SIZE, timeout_s: float = 5.0):
        self.url = url
        self.size = size
        self.timeout_s = timeout_s
        self._grab = RetriedGrab(self._fetch)
        self._grab(retry_on=NoFrame)  # fail now, in one line, if nothing answers

    @property
    def grab_retries(self) -> int:
        """Requests tried again so far, the one at start-up included."""
        return self._grab.retries

    def grab(self) -> np.ndarray:
        """Fetch and decode one frame; DeviceError when the URL gives no image in
        GRAB_TRIES tries."""
        return self._grab()

    def _fetch(self) -> np.ndarray:
        try:
            with urllib.request.urlopen(self.url, timeout=self.timeout_s) as reply:
                data = reply.read()
        except urllib.error.HTTPError as exc:
            raise NoFrame(
                f"field '--camera': snapshot URL {self.url!r} answered without a frame ({exc})"
            ) from None
        except (OSError, ValueError) as exc:
            raise DeviceError(
                f"field '--camera': snapshot URL {self.url!r} does not answer ({exc})"
            ) from None
        with quiet_opencv():
            image = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_GRAYSCALE)
        if image is None:
            raise NoFrame(f"field '--camera': {self.url!r} did not return an image")
        if (image.shape[1], image.shape[0]) != self.size:
            image = cv2.resize(image, self.size, interpolation=cv2.INTER_AREA)
        out: np.ndarray = image.astype(np.uint8)
        return out

    def close(self) -> None:
        """Nothing held between frames."""


IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff")


class ImageFileCamera:
    """A still image of the maze as a camera: every grab returns it (8-bit gray, its own
    size: the vision works at any resolution)."""

    def __init__(self, path: str) -> None:
        self.path = path
        allowed = f"(allowed: an existing {', '.join(IMAGE_SUFFIXES)} file)"
        if not Path(path).is_file():
            raise DeviceError(f"field '--camera': image {path!r} does not exist {allowed}")
        with quiet_opencv():
            image = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
        if image is None:
            raise DeviceError(
                f"field '--camera': image {path!r} cannot be read as an image {allowed}"
            )
        self.image: np.ndarray = np.asarray(image, np.uint8)
        self.grab_retries = 0  # an image is always there

    def grab(self) -> np.ndarray:
        """The image (a copy)."""
        return self.image.copy()

    def close(self) -> None:
        """Nothing held."""


def open_camera(text: str) -> OpenCVCamera | SnapshotCamera | ImageFileCamera:
    """`--camera` as given: `snapshot:URL`, an image file, a device index, a stream URL or
    a video file."""
    if text.startswith(SNAPSHOT_PREFIX):
        return SnapshotCamera(text[len(SNAPSHOT_PREFIX) :])
    if text.lower().endswith(IMAGE_SUFFIXES):
        return ImageFileCamera(text)
    return OpenCVCamera(parse_camera(text))
