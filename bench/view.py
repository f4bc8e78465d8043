"""The web view's cost to a run: the README's first command with and without a live view and
a client that follows it as the page does (events, and the camera picture on every new frame),
same seed, same process, alternating; and the latency from a record's write to its arrival.
Run: python -m bench.view [--quick] [--repeats 2]"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

import httpx2

from bench.common import machine
from mazelab.runs.config import RunConfig
from mazelab.runs.folder import StepLog
from mazelab.runs.launch import start_run
from mazelab.view.process import ViewProcess
from mazelab.view.server import bind

OVERHEAD_TARGET = 0.05


def follow(url: str, results: Any) -> None:
    """In a process of its own, as a browser would be: read the event stream as the page does,
    fetch the camera picture on each new frame; put (when it connected, arrival times,
    pictures fetched) on `results`."""
    arrived: list[float] = []
    frames = 0
    with httpx2.Client(base_url=url, timeout=None) as client:
        for _ in range(200):
            try:
                client.get("api/snapshot")
                break
            except httpx2.TransportError:
                time.sleep(0.05)
        connected = time.perf_counter()
        with client.stream("GET", "api/events?offset=0") as stream:
            kind = ""
            for line in stream.iter_lines():
                if line.startswith("event: "):
                    kind = line[7:]
                elif line.startswith("data: ") and kind == "records":
                    now = time.perf_counter()  # CLOCK_MONOTONIC: the same in every process
                    arrived += [now] * len(json.loads(line[6:])["records"])
                elif (
                    line.startswith("data: ")
                    and kind == "status"
                    and json.loads(line[6:]).get("frame")
                ):
                    client.get("api/frame.jpg")
                    frames += 1
                if kind == "end":
                    break
    results.put((connected, arrived, frames))


def one_run(config: RunConfig, viewed: bool) -> tuple[float, dict[str, Any], list[float]]:
    """Wall time and summary of one run; with `viewed`, also each record's latency [s]."""
    written: list[float] = []
    original = StepLog.append

    def timed_record(self: Any, record: dict[str, Any]) -> None:
        original(self, record)
        written.append(time.perf_counter())

    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(scratch) / "run"
        feed = server = follower = None
        spawn = multiprocessing.get_context("spawn")  # not a fork of a process with threads
        results: Any = spawn.Queue()
        if viewed:
            server = ViewProcess(folder, bind("127.0.0.1", 0)).start()
            feed = server.feed
            follower = spawn.Process(target=follow, args=(server.url, results))
            follower.start()
            feed.set_status("running")
        StepLog.append = timed_record  # type: ignore[method-assign]
        try:
            started = time.perf_counter()
            _, summary = start_run(config, folder, feed=feed)
            wall = time.perf_counter() - started
        finally:
            StepLog.append = original  # type: ignore[method-assign]
        latencies: list[float] = []
        if feed is not None and server is not None and follower is not None:
            feed.set_status("finished")
            time.sleep(0.6)  # as `run --view` does: the page hears how the run ended
            connected, arrived, frames = results.get(timeout=30)
            follower.join(timeout=10)
            server.stop()
            latencies = [  # records written once the client follows (not its backlog)
                a - w for a, w in zip(arrived, written, strict=False) if w >= connected
            ]
            return wall, {**summary, "view_frames_fetched": frames}, latencies
    return wall, dict(summary), latencies


def main() -> None:
    """Print the figures."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="lab-6x6-6, 5 trials")
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args()
    if args.quick:
        config = RunConfig(maze="lab-6x6-6", learner="env-dyna", trials=5, seed=0)
    else:
        config = RunConfig(maze="lab-15x15", learner="env-dyna", trials=10, seed=0)
    print(f"machine: {machine()}")
    print(f"run: {config.maze}, {config.learner}, {config.trials} trials, seed {config.seed}")
    plain: list[float] = []
    viewed: list[float] = []
    latencies: list[float] = []
    for k in range(args.repeats):  # alternate which goes first: the machine drifts
        for with_view in (k % 2 == 1, k % 2 == 0):
            wall, result, lat = one_run(config, viewed=with_view)
            (viewed if with_view else plain).append(wall)
            if with_view:
                seen = result
            else:
                base = result
            latencies += lat
        same = base["actions_per_trial"] == seen["actions_per_trial"]
        fetched = seen["view_frames_fetched"]
        print(f"  without view {plain[-1]:.1f} s, with view {viewed[-1]:.1f} s "
              f"({fetched} camera pictures fetched); same actions: {same}")  # fmt: skip
    overhead = min(viewed) / min(plain) - 1
    print(f"  view overhead (best of {args.repeats} each): {100 * overhead:+.1f}% "
          f"(target <= {100 * OVERHEAD_TARGET:.0f}%)")  # fmt: skip
    if latencies:
        ms = sorted(1e3 * x for x in latencies)
        print(f"  record write -> arrival: median {statistics.median(ms):.0f} ms, "
              f"95th percentile {ms[int(0.95 * (len(ms) - 1))]:.0f} ms, max {ms[-1]:.0f} ms "
              f"over {len(ms)} records")  # fmt: skip


if __name__ == "__main__":
    main()
