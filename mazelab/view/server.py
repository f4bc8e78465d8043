"""The web view's server: the page, a snapshot, server-sent events, the latest frame, and the
run folder's own files — nothing else, and nothing that changes the run.

Starlette and uvicorn come with the optional `view` extra (`pip install '.[view]'` in a checkout).
The server runs in a thread of its own (for `mazelab run --view`, in a child process:
`view.process`); the run never waits on it (it reads the step log from disk and the latest
frame from a one-slot feed).
"""

from __future__ import annotations

import asyncio
import json
import logging
import socket
import threading
import time
from collections.abc import AsyncIterator
from importlib import resources
from pathlib import Path
from typing import Any

from mazelab.errors import ConfigError
from mazelab.runs.folder import CONFIG, STEPS
from mazelab.view.folder_view import RunFolderView
from mazelab.view.live import FeedView
from mazelab.vision.annotate import annotated_jpeg

log = logging.getLogger(__name__)
STATIC_FILES = {"index.html": "text/html", "view.js": "text/javascript", "view.css": "text/css"}
POLL_S = 0.25  # how often the event stream looks for new records
FRAME_EVERY_S = 1.0  # a new camera picture at most this often (each costs the run's CPU)
QUIET_S = 20.0  # a log this long unchanged, with no summary, is a stopped run
MAX_RECORDS_PER_EVENT = 2000


def _missing_extra(field: str = "--view") -> ConfigError:
    return ConfigError(
        field,
        "the web view needs Starlette and uvicorn",
        allowed="pip install '.[view]' in the checkout, or pip install starlette uvicorn",
    )


def require_view_extra(field: str = "--view") -> None:
    """Refuse in one line, naming `field`, when the `view` extra (Starlette, uvicorn) is not
    installed: in the process that asks for a view, before it binds a port or a run makes its
    folder."""
    try:
        import starlette.applications  # noqa: F401 (their presence is the question)
        import uvicorn  # noqa: F401
    except ImportError:
        raise _missing_extra(field) from None


def _web() -> Any:
    """Starlette's pieces, or a one-line error naming the extra to install."""
    try:
        import starlette.applications
        import starlette.responses
        import starlette.routing
    except ImportError:
        raise _missing_extra() from None
    return starlette


class ViewSource:
    """The run folder behind the page (None until its config exists) and the live slot."""

    def __init__(self, folder: Path, feed: FeedView | None = None) -> None:
        self.folder = folder
        self.feed = feed
        self._view: RunFolderView | None = None
        self.streams = 0  # event streams open now (a stopping server lets them end)

    def view(self) -> RunFolderView | None:
        """The folder's view, once `mazelab run` has written its config."""
        if self._view is None and (self.folder / CONFIG).is_file():
            self._view = RunFolderView(self.folder)
        return self._view

    def status(self) -> dict[str, Any]:
        """running / finished / stopped (with the reason) / starting, and the latest frame."""
        view = self.view()
        feed = self.feed
        look = None if feed is None else feed.look
        frame = {"frame": None if look is None else look.number}
        if feed is not None:
            return {"status": feed.status, "reason": feed.reason, "live": True, **frame}
        if view is None:
            return {"status": "starting", "reason": "", "live": False, **frame}
        if view.finished():
            return {"status": "finished", "reason": "", "live": False, **frame}
        try:
            quiet = time.time() - (self.folder / STEPS).stat().st_mtime
        except FileNotFoundError:
            quiet = 0.0
        if quiet < QUIET_S:
            return {"status": "running", "reason": "", "live": False, **frame}
        reason = (
            f"no summary, and the step log has not grown for {quiet:.0f} s; continue it with "
            f"mazelab run --resume {self.folder}"
        )
        return {"status": "stopped", "reason": reason, "live": False, **frame}


def make_app(source: ViewSource) -> Any:
    """The Starlette application for one run folder."""
    web = _web()
    responses, routing = web.responses, web.routing
    not_found = responses.PlainTextResponse("not found", status_code=404)

    async def static(request: Any) -> Any:
        name = request.path_params.get("name", "index.html")
        if name not in STATIC_FILES:
            return not_found
        text = resources.files("mazelab.view").joinpath("static", name).read_text("utf-8")
        return responses.Response(text, media_type=STATIC_FILES[name])

    async def snapshot(request: Any) -> Any:
        view = source.view()
        body = {} if view is None else view.snapshot()
        return responses.JSONResponse({**body, **source.status()})

    async def frame(request: Any) -> Any:
        feed = source.feed
        look = None if feed is None else feed.look
        if look is None or feed is None:
            note = "no camera frame: this view replays the step log (frames are shown live only)"
            return responses.PlainTextResponse(note, status_code=404)
        data = await asyncio.to_thread(annotated_jpeg, look.frame, feed.calibration, look.detection)
        return responses.Response(data, media_type="image/jpeg")

    async def files(request: Any) -> Any:
        path = _inside(source.folder, request.path_params["path"])
        if path is None:
            return not_found
        return responses.FileResponse(path)

    async def events(request: Any) -> Any:
        offset = int(request.query_params.get("offset", "0") or 0)
        stream = _event_stream(source, max(0, offset), request.is_disconnected)
        return responses.StreamingResponse(
            stream, media_type="text/event-stream", headers={"Cache-Control": "no-cache"}
        )

    return web.applications.Starlette(
        routes=[
            routing.Route("/", static),
            routing.Route("/static/{name}", static),
            routing.Route("/api/snapshot", snapshot),
            routing.Route("/api/events", events),
            routing.Route("/api/frame.jpg", frame),
            routing.Route("/files/{path:path}", files),
        ]
    )


def _inside(folder: Path, relative: str) -> Path | None:
    """`folder/relative` if it is a file inside `folder` (no `..`, no absolute paths, no
    links out); None otherwise."""
    parts = relative.replace("\\", "/").split("/")
    if not relative or relative.startswith(("/", "\\")) or ".." in parts or ":" in parts[0]:
        return None
    root = folder.resolve()
    try:
        path = (root / relative).resolve()
    except (OSError, RuntimeError):
        return None
    if path == root or root not in path.parents or not path.is_file():
        return None
    return path


async def _event_stream(source: ViewSource, offset: int, gone: Any) -> AsyncIterator[str]:
    """Server-sent events: `records` as the log grows, `learner` when a checkpoint lands,
    `status` when it changes (with the latest frame's number), `end` once finished."""
    source.streams += 1
    try:
        async for event in _events(source, offset, gone):
            yield event
    finally:
        source.streams -= 1


async def _events(source: ViewSource, offset: int, gone: Any) -> AsyncIterator[str]:
    """`_event_stream`'s events."""
    last_status: dict[str, Any] | None = None
    last_learner: int | None = None
    frame_sent = 0.0
    while not await gone():
        view = source.view()
        if view is not None:
            records, offset = await asyncio.to_thread(view.records_since, offset)
            for start in range(0, len(records), MAX_RECORDS_PER_EVENT):
                chunk = records[start : start + MAX_RECORDS_PER_EVENT]
                yield _event("records", {"records": chunk, "offset": offset})
            learner = await asyncio.to_thread(view.learner_view)
            if learner is not None and learner.get("records") != last_learner:
                last_learner = learner.get("records")
                yield _event("learner", {"learner": learner, "link": view.link_stats()})
        status = source.status()
        ended = status["status"] in ("finished", "stopped")
        if last_status is not None and status["frame"] != last_status["frame"] and not ended:
            if time.monotonic() - frame_sent < FRAME_EVERY_S:  # the last status: the last frame
                status["frame"] = last_status["frame"]
            else:
                frame_sent = time.monotonic()
        if status != last_status:
            last_status = status
            yield _event("status", status)
        if ended and view is not None:
            more, _ = view.records_since(offset)
            if not more:
                summary = view.snapshot()
                yield _event("end", {"summary": summary["summary"], "link": summary["link"]})
                return
        await asyncio.sleep(POLL_S)


def _event(kind: str, data: dict[str, Any]) -> str:
    return f"event: {kind}\ndata: {json.dumps(data, separators=(',', ':'))}\n\n"


def bind(host: str, port: int, option: str = "--view-port") -> socket.socket:
    """A listening socket on host:port, or a one-line error naming `option` if the port is
    taken."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    try:
        sock.bind((host, port))
    except OSError as exc:
        sock.close()
        raise ConfigError(
            option, f"cannot serve on {host}:{port}: {exc.strerror or exc}",
            allowed="a free port (or 0 for any)",
        ) from None  # fmt: skip
    sock.listen(16)
    return sock


class ViewServer:
    """uvicorn serving `make_app(source)` on a bound socket, in a daemon thread."""

    def __init__(self, source: ViewSource, sock: socket.socket) -> None:
        try:
            import uvicorn
        except ImportError:
            raise _missing_extra() from None
        self.sock = sock
        host, port = sock.getsockname()[:2]
        self.url = f"http://{host}:{port}/"
        config = uvicorn.Config(make_app(source), log_level="warning", lifespan="off")
        self._server = uvicorn.Server(config)
        self._thread = threading.Thread(
            target=self._server.run, kwargs={"sockets": [sock]}, name="mazelab-view", daemon=True
        )

    def start(self) -> ViewServer:
        """Serve in the background; returns self."""
        self._thread.start()
        return self

    def stop(self) -> None:
        """Ask the server to finish its connections and stop (waits up to 5 s)."""
        self._server.should_exit = True
        self._thread.join(timeout=5.0)
        self.sock.close()
