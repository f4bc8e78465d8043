"""`mazelab view`: serve a run folder's web view; and the live view `mazelab run --view` opens."""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

from mazelab.cli.lists import port_number
from mazelab.view.live import LiveFeed

DEFAULT_PORT = 8765


def register(sub: Any) -> None:
    """Add `view`."""
    p = sub.add_parser("view", help="watch a run folder in a browser: live, or as a replay")
    p.add_argument("folder", type=Path, metavar="RUN_FOLDER", help="a folder `mazelab run` wrote")
    p.add_argument(
        "--port", type=port_number, default=DEFAULT_PORT, help="(%(default)s; 0: any free)"
    )
    p.add_argument(
        "--host", default="127.0.0.1", help="address to serve on (%(default)s: this machine only)"
    )
    p.set_defaults(handler=_view)


def add_view_options(p: argparse.ArgumentParser) -> None:
    """`run`'s --view, --view-port, --view-host."""
    p.add_argument("--view", action="store_true", help="serve a live web view of the run")
    p.add_argument("--view-port", type=port_number, default=DEFAULT_PORT, help="(%(default)s)")
    p.add_argument("--view-host", default="127.0.0.1", help="(%(default)s: this machine only)")


def _view(args: argparse.Namespace) -> int:
    from mazelab.view.folder_view import RunFolderView
    from mazelab.view.server import ViewServer, ViewSource, bind, require_view_extra

    require_view_extra("view")
    RunFolderView(args.folder)  # a folder that is not a run is refused before serving
    server = ViewServer(ViewSource(args.folder), bind(args.host, args.port, "--port")).start()
    print(f"view of {args.folder}: {server.url} (Ctrl-C stops serving)", flush=True)
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        server.stop()
        raise KeyboardInterrupt("the view stopped") from None


class LiveView:
    """The web view of a run this process is running (`run --view`)."""

    def __init__(self, args: argparse.Namespace, folder: Path) -> None:
        from mazelab.view.process import ViewProcess
        from mazelab.view.server import bind, require_view_extra

        require_view_extra()  # else the server's own process would fail after the run began
        sock = bind(args.view_host, args.view_port)  # a taken port fails before any folder
        self.server = ViewProcess(folder, sock).start()
        self.live = self.server.feed
        self.feed: LiveFeed | None = self.live
        print(f"live view: {self.server.url}", flush=True)

    def running(self) -> None:
        """The run is under way."""
        self.live.set_status("running")

    def close(self, status: str, reason: str = "") -> None:
        """Tell the page how the run ended, give it a moment to hear it, stop serving."""
        self.live.set_status(status, reason)
        time.sleep(0.6)
        self.server.stop()


class NoView:
    """What `run` has without --view: no feed, nothing to tell."""

    feed: LiveFeed | None = None

    def running(self) -> None:
        """Nothing to tell."""

    def close(self, status: str, reason: str = "") -> None:
        """Nothing to stop."""
