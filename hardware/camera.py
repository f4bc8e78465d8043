"""The lab's overhead camera through OpenCV: device index, URL or video file, 8-bit gray."""

from __future__ import annotations

import logging

import cv2
import numpy as np

from mazelab.errors import DeviceError

log = logging.getLogger(__name__)
FRAME_SIZE = (512, 480)  # the paper's 512 × 480 frames


class OpenCVCamera:
    """`cv2.VideoCapture` as a Camera; frames converted to gray and scaled to 512 × 480."""

    def __init__(self, source: int | str, size: tuple[int, int] = FRAME_SIZE) -> None:
        self.source = source
        self.size = size
        previous = cv2.utils.logging.getLogLevel()
        cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_SILENT)  # we say it in one line
        try:
            self._capture = cv2.VideoCapture(source)
        finally:
            cv2.utils.logging.setLogLevel(previous)
        if not self._capture.isOpened():
            self._capture.release()
            kind = "camera" if isinstance(source, int) else "video source"
            raise DeviceError(
                f"field '--camera': {kind} {source!r} does not open "
                "(allowed: a device index such as 0, a stream URL or a video file)"
            )

    def grab(self) -> np.ndarray:
        """The next frame as uint8 gray at `size`; DeviceError when none can be read."""
        ok, frame = self._capture.read()
        if not ok or frame is None:
            raise DeviceError(f"field '--camera': no frame could be read from {self.source!r}")
        gray = frame if frame.ndim == 2 else cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY)
        if (gray.shape[1], gray.shape[0]) != self.size:
            gray = cv2.resize(gray, self.size, interpolation=cv2.INTER_AREA)
        out: np.ndarray = gray.astype(np.uint8)
        return out

    def close(self) -> None:
        """Release the device."""
        self._capture.release()


def parse_camera(text: str) -> int | str:
    """'0' → device 0; anything else is a URL or a file path."""
    return int(text) if text.isdigit() else text
