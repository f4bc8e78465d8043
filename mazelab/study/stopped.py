"""A study's run that stopped — a robot the loop could not bring back, a link that went down,
a camera that could not see the grid — is an outcome to count, not a broken piece: the
statuses a piece's record takes, the run that raises its stop as `RunStopped`, and what the
stopped run's step log holds up to the stop."""

from __future__ import annotations

import json
import logging
from collections import Counter
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from mazelab.errors import ConfigError, MazelabError
from mazelab.interface.records import RecordKind
from mazelab.runs.config import RunConfig
from mazelab.runs.folder import STEPS
from mazelab.runs.launch import run_or_resume
from mazelab.runs.summary import RunSummary
from mazelab.stats import count_text

log = logging.getLogger(__name__)
OK = "ok"
STOPPED = "stopped"  # the run stopped: its reason and what it did are kept; not run again
FAILED = "failed"  # the piece broke: its error is kept; `--retry-failed` runs it again


class RunStopped(Exception):
    """A study's twin run stopped; `reason` is the loop's one line, `so_far` what the run's
    step log holds (see `step_log_counts`)."""

    def __init__(self, reason: str, so_far: dict[str, Any]) -> None:
        super().__init__(reason)
        self.reason = reason
        self.so_far = so_far


def run_or_stop(folder: Path, config: RunConfig) -> RunSummary:
    """`run_or_resume`, with the loop's stop raised as `RunStopped` (a bad setting stays a
    `ConfigError`: that is the piece's fault, not the robot's)."""
    try:
        return run_or_resume(folder, config)
    except ConfigError:
        raise
    except MazelabError as exc:
        raise RunStopped(f"{type(exc).__name__}: {exc}", step_log_counts(folder)) from exc


def stopped_fields(stop: RunStopped) -> dict[str, Any]:
    """What a stopped piece's record holds beside its key: the status, the reason and what
    the run did up to there."""
    return {"status": STOPPED, "stop": stop.reason, "so_far": stop.so_far}


def stopped_record(key: str, stop: RunStopped) -> dict[str, Any]:
    """The record of the piece `key` whose run stopped (and a log line saying so)."""
    log.info("%s stopped: %s", key, stop.reason)
    return {"key": key, **stopped_fields(stop)}


def is_stopped(record: dict[str, Any]) -> bool:
    """Whether a piece's run stopped (the fault study keeps a stop as an ok result that did
    not finish)."""
    if record["status"] == OK:
        return record.get("result", {}).get("finished") is False
    return bool(record["status"] == STOPPED)


def count_statuses(records: Iterable[dict[str, Any]]) -> dict[str, int]:
    """How many of `records` stopped and how many failed."""
    records = list(records)
    return {
        "stopped": sum(is_stopped(r) for r in records),
        "failed": sum(r["status"] == FAILED for r in records),
    }


def stops_and_failures(
    records: Iterable[dict[str, Any]], stopped_title: str, failed_title: str, quote: str = ""
) -> list[str]:
    """A report's lines for the pieces that stopped (how far each came, and why) and those
    that failed (their errors), each list under its title; none for an empty list. Keys are
    wrapped in `quote` (a backtick, say)."""
    records = list(records)
    lines: list[str] = []
    stopped = [r for r in records if r["status"] == STOPPED]
    if stopped:
        lines += ["", stopped_title, ""]
        lines += [f"- {quote}{r['key']}{quote} (after {after_text(r['so_far'])}): {r['stop']}"
                  for r in stopped]  # fmt: skip
    failed = [r for r in records if r["status"] == FAILED]
    if failed:
        lines += ["", failed_title, ""]
        lines += [f"- {quote}{r['key']}{quote}: {r['error']}" for r in failed]
    return lines


def after_text(so_far: dict[str, Any]) -> str:
    """How far a stopped run came: "812 actions, 3 trials at the goal"."""
    return (
        f"{count_text(so_far['total_actions'], 'action')}, "
        f"{count_text(so_far['trials_done'], 'trial')} at the goal"
    )


def step_log_counts(run: Path | None) -> dict[str, Any]:
    """What a stopped run's step log holds: trials ended at the goal, learning steps,
    corrections, interventions, ALIGNs, time-outs of learning steps (none when it never
    began, or `run` is None: a run that never started)."""
    kinds: Counter[str] = Counter()
    goals = timeouts = 0
    path = None if run is None else run / STEPS
    lines = path.read_text(encoding="utf-8").splitlines() if path and path.exists() else []
    for line in lines:
        record = json.loads(line)
        kinds[record["kind"]] += 1
        if record["kind"] == RecordKind.RESULT:
            goals += record.get("reward", 0) > 0
            timeouts += record.get("outcome") == "TIMEOUT"
    return {
        "trials_done": goals,
        "total_actions": kinds[RecordKind.RESULT],
        "final_path": None,
        "on_shortest": False,
        "corrections": kinds[RecordKind.CORRECTION],
        "interventions": kinds[RecordKind.INTERVENTION],
        "aligns": kinds[RecordKind.ALIGN],
        "timeouts": timeouts,
        "link_retries": None,
    }
