"""The twin's overhead camera over HTTP, as a lab's IP camera or mjpg-streamer offers it:
`GET /frame.png` returns a fresh frame (a still-image URL, `--camera snapshot:URL`), and
`GET /stream.mjpg` streams JPEG frames at STREAM_FPS (multipart/x-mixed-replace, a stream
URL `--camera` opens with OpenCV). Frames are rendered by whoever owns the simulator
(PyBullet is single-threaded), through the `render` callable, which takes the image's file
extension."""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

log = logging.getLogger(__name__)
FRAME_PATH = "/frame.png"
STREAM_PATH = "/stream.mjpg"
STREAM_FPS = 15.0  # a webcam's MJPEG stream at a modest rate
BOUNDARY = "frame"

Render = Callable[[str], bytes]  # ".png" or ".jpg" -> the encoded frame


class CameraHttpServer:
    """Serves frames from `render` on 127.0.0.1:`port` (0 picks a free port): one PNG per
    request at `url`, an endless MJPEG stream at `stream_url` (`stream_fps` frames a
    second, each rendered as it is sent)."""

    def __init__(
        self,
        render: Render,
        port: int = 0,
        host: str = "127.0.0.1",
        stream_fps: float = STREAM_FPS,
    ) -> None:
        self._closing = threading.Event()
        handler = _handler_for(render, 1.0 / stream_fps, self._closing)
        self._server = ThreadingHTTPServer((host, port), handler)
        self._server.daemon_threads = True
        self.host = host
        self.port = int(self._server.server_address[1])
        self._thread = threading.Thread(target=self._server.serve_forever, daemon=True)

    @property
    def url(self) -> str:
        """The frame URL, as `--camera snapshot:URL` takes it."""
        return f"http://{self.host}:{self.port}{FRAME_PATH}"

    @property
    def stream_url(self) -> str:
        """The MJPEG stream's URL, as `--camera URL` takes it."""
        return f"http://{self.host}:{self.port}{STREAM_PATH}"

    def start(self) -> None:
        """Serve in a background thread."""
        self._thread.start()

    def close(self) -> None:
        """Stop serving (streams end after their current frame) and release the socket."""
        self._closing.set()
        self._server.shutdown()
        self._server.server_close()


def _handler_for(
    render: Render, interval_s: float, closing: threading.Event
) -> type[BaseHTTPRequestHandler]:
    class FrameHandler(BaseHTTPRequestHandler):
        def do_GET(self) -> None:
            path = self.path.split("?")[0]
            if path == FRAME_PATH:
                self._frame()
            elif path == STREAM_PATH:
                self._stream()
            else:
                self.send_error(404, f"only {FRAME_PATH} and {STREAM_PATH} are served")

        def _frame(self) -> None:
            try:
                data = render(".png")
            except Exception as exc:  # report to the client, keep serving
                log.warning("camera frame failed: %s", exc)
                self.send_error(503, "no frame")
                return
            self.send_response(200)
            self.send_header("Content-Type", "image/png")
            self.send_header("Content-Length", str(len(data)))
            self.end_headers()
            self.wfile.write(data)

        def _stream(self) -> None:
            self.send_response(200)
            self.send_header("Content-Type", f"multipart/x-mixed-replace; boundary={BOUNDARY}")
            self.end_headers()
            due = time.monotonic()
            while not closing.is_set():
                try:
                    data = render(".jpg")
                except Exception as exc:  # a dropped frame: the stream goes on
                    log.debug("stream frame failed: %s", exc)
                    data = None
                if data is not None:
                    head = f"--{BOUNDARY}\r\nContent-Type: image/jpeg\r\n"
                    head += f"Content-Length: {len(data)}\r\n\r\n"
                    try:
                        self.wfile.write(head.encode() + data + b"\r\n")
                    except OSError:  # the client went away
                        return
                due = max(due + interval_s, time.monotonic())
                time.sleep(max(0.0, due - time.monotonic()))

        def log_message(self, format: str, *args: object) -> None:
            log.debug("camera http: " + format, *args)

    return FrameHandler
