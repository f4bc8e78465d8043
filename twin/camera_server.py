"""The twin's overhead camera over HTTP: `GET /frame.png` returns a fresh frame, as an IP
camera's still-image URL does. Frames are rendered by whoever owns the simulator (PyBullet
is single-threaded), through the `render` callable."""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

log = logging.getLogger(__name__)
FRAME_PATH = "/frame.png"


class CameraHttpServer:
    """Serves PNG frames from `render` on 127.0.0.1:`port` (0 picks a free port)."""

    def __init__(self, render: Callable[[], bytes], port: int = 0, host: str = "127.0.0.1"):
        handler = _handler_for(render)
        self._server = ThreadingHTTPServer((host, port), handler)
        self._server.daemon_threads = True
        self.host = host
        self.port = int(self._server.server_address[1])
        self._thread = threading.Thread(target=self._server.serve_forever, daemon=True)

    @property
    def url(self) -> str:
        """The frame URL, as `--camera snapshot:URL` takes it."""
        return f"http://{self.host}:{self.port}{FRAME_PATH}"

    def start(self) -> None:
        """Serve in a background thread."""
        self._thread.start()

    def close(self) -> None:
        """Stop serving and release the socket."""
        self._server.shutdown()
        self._server.server_close()


def _handler_for(render: Callable[[], bytes]) -> type[BaseHTTPRequestHandler]:
    class FrameHandler(BaseHTTPRequestHandler):
        def do_GET(self) -> None:
            if self.path.split("?")[0] != FRAME_PATH:
                self.send_error(404, f"only {FRAME_PATH} is served")
                return
            try:
                data = render()
            except Exception as exc:  # report to the client, keep serving
                log.warning("camera frame failed: %s", exc)
                self.send_error(503, "no frame")
                return
            self.send_response(200)
            self.send_header("Content-Type", "image/png")
            self.send_header("Content-Length", str(len(data)))
            self.end_headers()
            self.wfile.write(data)

        def log_message(self, format: str, *args: object) -> None:
            log.debug("camera http: " + format, *args)

    return FrameHandler
