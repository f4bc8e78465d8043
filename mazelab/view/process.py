"""The live view's server in a process of its own, so that serving the page never takes the
run's interpreter (its lock, its core): the run writes its latest look into shared memory
(`shared_feed`), the child reads the run folder from disk and that block."""

from __future__ import annotations

import logging
import multiprocessing
import os
import signal
import socket
import time
from pathlib import Path
from typing import Any

from mazelab.view.server import ViewServer, ViewSource
from mazelab.view.shared_feed import SharedFeedReader, SharedFeedWriter

log = logging.getLogger(__name__)
END_GRACE_S = 5.0  # how long a stopping server lets open event streams send their end
STOP_WAIT_S = END_GRACE_S + 5.0
NICENESS = 10  # the server yields the CPU to the run: on a busy machine the page waits


def _serve(folder: Path, feed_name: str, sock: socket.socket, stop: Any) -> None:
    """The child: serve `folder` and the shared feed until `stop` is set or the run's
    process is gone."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the run's: it then says why
    if hasattr(os, "nice"):
        os.nice(NICENESS)
    parent = os.getppid()
    reader = SharedFeedReader(feed_name)
    source = ViewSource(folder, reader)
    server = ViewServer(source, sock).start()
    try:
        while not stop.wait(0.2):
            if os.getppid() != parent:  # the run was killed: do not serve on alone
                break
        deadline = time.monotonic() + END_GRACE_S
        while source.streams and time.monotonic() < deadline:
            time.sleep(0.1)  # open pages hear how the run ended (a stalled one is not waited)
    finally:
        server.stop()
        reader.close()


class ViewProcess:
    """The web view of a run in this process, served by a child process on `sock`."""

    def __init__(self, folder: Path, sock: socket.socket) -> None:
        context = multiprocessing.get_context("spawn")  # never fork a process running physics
        self.feed = SharedFeedWriter()
        host, port = sock.getsockname()[:2]
        self.url = f"http://{host}:{port}/"
        self._stop = context.Event()
        self._process = context.Process(
            target=_serve, args=(folder, self.feed.name, sock, self._stop),
            name="mazelab-view", daemon=True,
        )  # fmt: skip
        self._sock = sock

    def start(self) -> ViewProcess:
        """Start serving; returns self."""
        self._process.start()
        self._sock.close()  # the child holds its own copy
        return self

    def stop(self) -> None:
        """Stop the child (it finishes its connections), then free the shared block."""
        self._stop.set()
        self._process.join(timeout=STOP_WAIT_S)
        if self._process.is_alive():
            log.warning("view: the server did not stop in %.0f s; terminating it", STOP_WAIT_S)
            self._process.terminate()
            self._process.join(timeout=STOP_WAIT_S)
        self.feed.close()
