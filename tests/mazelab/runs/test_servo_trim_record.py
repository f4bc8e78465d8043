"""A run's summary records the servo trim the robot's firmware learned from its squarings
(its STATUS at the run's end), and a robot that does not answer that STATUS costs the run
nothing but the figure."""

from __future__ import annotations

import json
import logging
from pathlib import Path

import pytest

from mazelab.cli.main import main
from mazelab.interface.state import LoopState
from mazelab.runs.config import RunConfig
from mazelab.runs.opening import open_run
from mazelab.runs.settings import TwinSettings
from twin.sim_link import LinkFaults

pytestmark = pytest.mark.slow
DRIFT = TwinSettings(drift=0.03)  # the left servo 3% faster: the firmware slows it


def test_the_summary_holds_the_trim_the_firmware_learned(tmp_path: Path) -> None:
    config = RunConfig(maze="lab-6x6-6", trials=2, seed=0, fsync=False, twin=DRIFT)
    run = open_run(config, tmp_path / "run")
    try:
        summary = run.run()
        learned = run.backend.twin.firmware.trim_per_mille
    finally:
        run.close()
    assert learned > 0, f"3% faster left servo: the firmware should slow it, trim {learned}"
    assert summary["servo_trim_per_mille"] == learned, "the summary's trim is not the robot's"
    on_disk = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert on_disk["servo_trim_per_mille"] == learned, "summary.json lost the trim"


def test_a_robot_silent_at_the_end_keeps_the_run_and_records_no_trim(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    config = RunConfig(maze="lab-6x6-6", trials=1, seed=0, fsync=False, twin=DRIFT)
    run = open_run(config, tmp_path / "run")
    link = run.backend.twin.link

    def cut_after_the_last_step(state: LoopState, trials: int) -> None:
        if state.trial >= trials:  # the learning is over: only the STATUS is left to send
            link.faults = LinkFaults(disconnect_at_s=0.0)

    try:
        with caplog.at_level(logging.WARNING, logger="mazelab.runs.run"):
            summary = run.run(cut_after_the_last_step)
    finally:
        run.close()
    assert summary["servo_trim_per_mille"] is None, "no answer, yet a trim was recorded"
    assert summary["trials"] == 1, "the run's trial is lost"
    assert summary["total_actions"] > 0, "the run's actions are lost"
    assert (tmp_path / "run" / "summary.json").exists(), "summary.json was not written"
    assert any("servo trim not recorded" in r.getMessage() for r in caplog.records), (
        f"no warning that the trim is missing: {[r.getMessage() for r in caplog.records]}"
    )


def test_mazelab_run_prints_the_trim(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    argv = ["run", "--maze", "lab-6x6-6", "--trials", "1", "--drift", "0.03", "--out", str(out)]
    assert main(argv) == 0
    trim = json.loads((out / "summary.json").read_text())["servo_trim_per_mille"]
    line = f"servo trim {abs(trim) / 10:.1f}% (the left servo slowed) at the end"
    assert line in capsys.readouterr().out, f"the run's printout lacks {line!r}"
