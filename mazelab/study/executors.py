"""Executors for a list of independent runs: a local process pool, or Ray (local or a
cluster). The same seed gives the same record whichever runs it. A spec is any picklable
value its `work` function takes (the surfaces study's RunSpec, the transfer study's)."""

from __future__ import annotations

import logging
import multiprocessing
import socket
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from typing import Any, Protocol

from mazelab.errors import ConfigError
from mazelab.study.worker import execute

log = logging.getLogger(__name__)
Record = dict[str, Any]
CONNECT_TIMEOUT_S = 5.0  # a cluster's head that does not take a connection in this long is down
RAY_ADDRESSES = "local, auto, or host:port / ray://host:port of a running cluster's head"


class Executor(Protocol):
    """Runs specs and yields their records as they finish."""

    name: str
    running: int

    def run(self, specs: Sequence[Any]) -> Iterator[Record]:
        """Each spec's record, in completion order."""


class LocalPool:
    """`jobs` worker processes (spawned: each builds its own PyBullet clients); jobs = 1
    runs in this process."""

    def __init__(self, jobs: int, work: Callable[[Any], Record] = execute) -> None:
        if jobs < 1:
            raise ConfigError("--jobs", f"{jobs}", allowed=">= 1")
        self.jobs = jobs
        self.work = work
        self.name = f"local pool of {jobs}"
        self.running = 0

    def run(self, specs: Sequence[Any]) -> Iterator[Record]:
        """Run them, at most `jobs` at a time."""
        if self.jobs == 1:
            for spec in specs:
                self.running = 1
                yield self.work(spec)
            self.running = 0
            return
        context = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(max_workers=self.jobs, mp_context=context) as pool:
            pending: set[Future[Record]] = {pool.submit(self.work, spec) for spec in specs}
            self.running = min(self.jobs, len(pending))
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                self.running = min(self.jobs, len(pending))  # what is left, as it is reported
                for future in done:
                    yield future.result()
        self.running = 0


class RayExecutor:
    """Ray tasks, one per run: `address` "local" starts a local cluster of `jobs` CPUs,
    "auto" or "ray://host:port" joins a running one (`pip install '.[cluster]'` in a checkout)."""

    def __init__(self, address: str, jobs: int, work: Callable[[Any], Record] = execute):
        try:
            import ray
        except ImportError:
            raise ConfigError(
                "--ray",
                "Ray is not installed",
                allowed="pip install '.[cluster]' in the checkout, or pip install ray",
            ) from None
        self.ray = ray
        if not ray.is_initialized():
            if address == "local":
                ray.init(num_cpus=jobs, include_dashboard=False, log_to_driver=False)
            else:
                check_reachable(address)
                ray.init(address=address, log_to_driver=False)
        self.remote = ray.remote(num_cpus=1)(work)
        self.name = f"Ray at {address}"
        self.running = 0

    def run(self, specs: Sequence[Any]) -> Iterator[Record]:
        """Submit every run; yield records as tasks finish."""
        pending = [self.remote.remote(spec) for spec in specs]
        self.running = len(pending)
        while pending:
            done, pending = self.ray.wait(pending, num_returns=1)
            self.running = len(pending)  # what is left, as it is reported
            for ref in done:
                yield self.ray.get(ref)
        self.running = 0


def check_reachable(address: str, timeout_s: float = CONNECT_TIMEOUT_S) -> None:
    """A ConfigError naming --ray if nothing answers at a cluster `address` ("host:port" or
    "ray://host:port") within `timeout_s`: Ray itself retries for minutes, printing a warning
    every few seconds. "auto" is left to Ray (it finds the cluster this machine belongs to)."""
    if address == "auto":
        return
    host, _, port_text = address.removeprefix("ray://").rpartition(":")
    if not host or not port_text.isdigit():
        raise ConfigError("--ray", f"{address!r} is not a cluster address", allowed=RAY_ADDRESSES)
    try:
        socket.create_connection((host, int(port_text)), timeout=timeout_s).close()
    except OSError as exc:
        raise ConfigError(
            "--ray", f"no Ray cluster answers at {address} ({exc})", allowed=RAY_ADDRESSES
        ) from None
