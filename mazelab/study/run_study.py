"""Run a study: plan, skip what is finished, execute the rest, aggregate, report."""

from __future__ import annotations

import json
import logging
from collections.abc import Callable
from pathlib import Path
from typing import Any

from mazelab.errors import ConfigError
from mazelab.runs.folder import write_json_atomic
from mazelab.study.aggregate import Record, group_stats, write_csv
from mazelab.study.executors import Executor
from mazelab.study.plan import RunSpec, StudySpec, plan_runs
from mazelab.study.report import markdown, plot_detection, plot_learning
from mazelab.study.stopped import FAILED, count_statuses
from mazelab.study.worker import RESULT

log = logging.getLogger(__name__)
STUDY = "study.json"
Progress = Callable[[int, int, int, int], None]  # done, running, failed, total


def run_study(
    spec: StudySpec,
    folder: Path,
    executor: Executor,
    progress: Progress | None = None,
    retry_failed: bool = False,
) -> dict[str, Any]:
    """Every run of `spec` into `folder` (finished ones are kept: an interrupted study
    resumes); writes runs.csv, summary.json, detection.png, learning.png, report.md."""
    _claim(folder, spec)
    specs = plan_runs(spec, folder)
    records: dict[str, Record] = {}
    todo: list[RunSpec] = []
    for run in specs:
        previous = _finished(run, retry_failed)
        if previous is None:
            todo.append(run)
        else:
            records[run.key] = previous
    log.info("%d runs, %d finished before, %d to run", len(specs), len(records), len(todo))
    failed = sum(r["status"] == FAILED for r in records.values())
    if progress is not None:
        progress(len(records), 0, failed, len(specs))
    for record in executor.run(todo):
        records[record["key"]] = record
        failed += record["status"] == FAILED
        if progress is not None:
            progress(len(records), executor.running, failed, len(specs))
    ordered = [records[run.key] for run in specs]
    return _report(spec, folder, ordered, executor.name, skipped=len(specs) - len(todo))


def _claim(folder: Path, spec: StudySpec) -> None:
    claim_folder(folder, spec.as_dict())


def claim_folder(folder: Path, wanted: dict[str, Any]) -> None:
    """study.json names what the folder holds; a different study there is an error."""
    path = folder / STUDY
    if path.exists():
        held = json.loads(path.read_text(encoding="utf-8"))
        if held != json.loads(json.dumps(wanted)):
            raise ConfigError(
                "--out", f"{folder} holds another study ({STUDY} differs)",
                allowed="the same options to resume it, or a new folder",
            )  # fmt: skip
        return
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError(
            "--out", f"cannot make {folder}: {exc.strerror or exc}",
            allowed="a folder this user can write",
        ) from None  # fmt: skip
    write_json_atomic(path, wanted)


def _finished(run: RunSpec, retry_failed: bool) -> Record | None:
    return finished_record(run.folder / RESULT, retry_failed)


def run_pieces(
    specs: list[Any],
    result_name: str,
    executor: Executor,
    records: dict[str, Record],
    total: int,
    progress: Progress | None = None,
    retry_failed: bool = False,
) -> None:
    """Run every spec (with `.key`, `.folder`) whose `result_name` record is not there yet;
    finished and new records go into `records`; progress over `total`."""
    todo = []
    for spec in specs:
        old = finished_record(spec.folder / result_name, retry_failed)
        if old is None:
            todo.append(spec)
        else:
            records[spec.key] = old
    for record in executor.run(todo):
        records[record["key"]] = record
        if progress is not None:
            failed = sum(r["status"] == FAILED for r in records.values())
            progress(len(records), executor.running, failed, total)


def run_planned(
    study: Any,
    folder: Path,
    result_name: str,
    executor: Executor,
    progress: Progress | None = None,
    retry_failed: bool = False,
) -> tuple[dict[str, Any], list[Record]]:
    """Claim `folder` for `study` (with `as_dict()` and `plan(folder)`), run the pieces of its
    plan without a `result_name` record yet; the summary's head (the study, its executor,
    the pieces, how many stopped and how many failed) and every piece's record, in the
    plan's order."""
    claim_folder(folder, study.as_dict())
    specs = study.plan(folder)
    records: dict[str, Record] = {}
    run_pieces(specs, result_name, executor, records, len(specs), progress, retry_failed)
    ordered = [records[spec.key] for spec in specs]
    head = {
        "study": {**study.as_dict(), "executor": executor.name},
        "runs": len(specs),
        **count_statuses(ordered),
    }
    return head, ordered


def finished_record(path: Path, retry_failed: bool) -> Record | None:
    """A piece's result record if it is done: finished or stopped, or failed and not
    `retry_failed`."""
    if not path.exists():
        return None
    record: Record = json.loads(path.read_text(encoding="utf-8"))
    if record["status"] == FAILED and retry_failed:
        return None
    return record


def _report(
    spec: StudySpec, folder: Path, records: list[Record], executor: str, skipped: int
) -> dict[str, Any]:
    groups = group_stats(records)
    study = {**spec.as_dict(), "executor": executor}
    summary = {
        "study": study,
        "runs": len(records),
        **count_statuses(records),
        "resumed_finished": skipped,
        "groups": groups,
    }
    write_csv(records, folder / "runs.csv")
    write_json_atomic(folder / "summary.json", summary)
    plot_detection(groups, folder / "detection.png")
    plot_learning(records, folder / "learning.png", f"{spec.maze}: actions per trial")
    (folder / "report.md").write_text(markdown(study, groups, records), encoding="utf-8")
    return summary
