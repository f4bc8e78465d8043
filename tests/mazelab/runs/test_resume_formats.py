"""Checkpoints keep named keys; one written in 0.10.0's layout (positional lists for the
loop's counters, heading and pending move, the parser's statistics, the clock, the
missed-line state, the last look, the tracker's window and the readings) still resumes, and
the resumed run equals the uninterrupted one record for record."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from mazelab.interface.state import ADDED_COUNTERS, COUNTERS, LoopState
from mazelab.link.parser import PARSER_STATS
from mazelab.runs.config import RunConfig
from mazelab.runs.folder import StepLog
from mazelab.runs.launch import resume_run, start_run
from mazelab.runs.settings import TwinSettings

STOP_AFTER_STEPS = 23  # past a few checkpoints (every 7 steps), before the run's end
READINGS_ORDER = ("ir_counts", "ir_detected", "line_counts", "line_detected", "touch")


class Stop(Exception):
    """Raised by the progress hook: the run stops as if interrupted."""


def _stop_after(steps: int) -> Any:
    seen = [0]

    def progress(state: LoopState, trials: int) -> None:
        seen[0] += 1
        if seen[0] >= steps:
            raise Stop

    return progress


def _as_0_10(checkpoint: dict[str, Any]) -> dict[str, Any]:
    """The same checkpoint in 0.10.0's layout."""
    old: dict[str, Any] = json.loads(json.dumps(checkpoint))
    loop = old["loop"]
    loop["counters"] = [loop["counters"][k] for k in COUNTERS]
    loop["heading"] = [loop.pop("heading_offset"), loop.pop("heading_fixes")]
    if loop["pending_move"] is not None:
        loop["pending_move"] = [loop["pending_move"]["cell"], loop["pending_move"]["direction"]]
    parser = old["client"]["parser"]
    parser["stats"] = [parser["stats"][k] for k in PARSER_STATS]
    twin = old["twin"]
    clock = twin["clock"]
    twin["clock"] = [clock["ticks"], clock["tick_s"], clock["offset_s"]]
    line = twin["line_miss"]
    twin["line_miss"] = [line["miss_draws"], line["crossing"], line["blind"], line["missed"]]
    vision = old["vision"]
    last = vision["last"]
    if last is not None:
        vision["last"] = [last["u"], last["v"], last["cell"], last["confidence"]]
    vision["tracker"] = vision.pop("detector")["last"]
    readings = old["readings"]
    if readings is not None:
        heading = "NESW".index(readings["heading"])
        old["readings"] = [readings[k] for k in READINGS_ORDER] + [heading]
    return old


@pytest.fixture(scope="module")
def whole_and_stopped(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """One uninterrupted run and the same run stopped after STOP_AFTER_STEPS steps."""
    root = tmp_path_factory.mktemp("formats")
    config = RunConfig(maze="lab-6x6-6", learner="q", trials=3, seed=1, checkpoint_every=7,
                       twin=TwinSettings(line_miss=0.05))  # fmt: skip
    whole, _ = start_run(config, root / "whole")
    with pytest.raises(Stop):
        start_run(config, root / "stopped", progress=_stop_after(STOP_AFTER_STEPS))
    return whole, root / "stopped"


@pytest.mark.slow
def test_a_checkpoint_names_its_fields(whole_and_stopped: tuple[Path, Path]) -> None:
    _, stopped = whole_and_stopped
    data = json.loads((stopped / "checkpoint.json").read_text())
    assert set(data["loop"]["counters"]) == {*COUNTERS, *ADDED_COUNTERS}
    assert {"heading_offset", "heading_fixes", "pending_move"} <= set(data["loop"])
    assert set(data["client"]["parser"]["stats"]) == set(PARSER_STATS)
    assert set(data["twin"]["clock"]) == {"ticks", "tick_s", "offset_s"}
    assert set(data["twin"]["line_miss"]) == {"miss_draws", "crossing", "blind", "missed"}
    assert set(data["vision"]) == {"last", "fresh", "detector"}
    assert set(data["vision"]["last"]) == {"u", "v", "cell", "confidence"}
    assert set(data["vision"]["detector"]) == {"last"}, "the runs' tracker keeps its window"
    if data["readings"] is not None:
        assert set(data["readings"]) == {*READINGS_ORDER, "heading"}


@pytest.mark.slow
@pytest.mark.parametrize("layout", ["0.11", "0.10"])
def test_a_stopped_run_resumes_to_the_uninterrupted_run(
    layout: str, whole_and_stopped: tuple[Path, Path], tmp_path: Path
) -> None:
    whole, stopped = whole_and_stopped
    folder = tmp_path / "resumed"
    folder.mkdir()
    for path in stopped.iterdir():
        (folder / path.name).write_bytes(path.read_bytes())
    if layout == "0.10":
        data = json.loads((folder / "checkpoint.json").read_text())
        (folder / "checkpoint.json").write_text(json.dumps(_as_0_10(data)))
    resumed = resume_run(folder)
    expected = json.loads((whole / "summary.json").read_text())
    assert resumed["actions_per_trial"] == expected["actions_per_trial"], layout
    assert resumed["final_path"] == expected["final_path"], layout
    assert resumed["corrections"] == expected["corrections"], layout
    assert resumed["link"] == expected["link"], f"the link's counts after a {layout} resume"
    assert resumed["robot_seconds"] == expected["robot_seconds"], layout
    got, want = StepLog.read(folder / "steps.jsonl"), StepLog.read(whole / "steps.jsonl")
    assert len(got) == len(want), f"{len(got)} records after resuming, {len(want)} in one go"
    differs = next((i for i, (a, b) in enumerate(zip(got, want, strict=True)) if a != b), None)
    assert differs is None, f"record {differs} differs after resuming a {layout} checkpoint"
