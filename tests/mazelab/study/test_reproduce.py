"""`mazelab reproduce` at toy size: both parts run, the figures and the report appear."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from mazelab.cli.main import main


@pytest.mark.slow
def test_reproduce_writes_the_grid_table_the_twin_figures_and_a_report(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["reproduce", "--grid-seeds", "2", "--grid-trials", "40", "--twin-seeds", "1",
            "--twin-trials", "2", "--mazes", "lab-6x6-6", "--out", str(tmp_path)]  # fmt: skip
    assert main(argv) == 0
    report = (tmp_path / "report.md").read_text()
    assert "80156" not in report, "40 trials are not the paper's 1000: no side-by-side"
    assert "set beside ours only at --grid-trials 1000" in report
    assert "| lab-6x6-6/q | 1 (0) |" in report
    assert (tmp_path / "fig10.png").stat().st_size > 0, "Q vs Q(λ) on the 6x6 maze"
    assert not (tmp_path / "fig7.png").exists(), "lab-15x15 was not asked for"
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["twin"]["lab-6x6-6/q-lambda"]["runs"] == 1
    assert (tmp_path / "grid" / "curves.png").exists()
    assert "wrote" in capsys.readouterr().out
    # the same folder with another twin setting: refused in one line, nothing touched
    again = list(argv)
    again[argv.index("--twin-trials") + 1] = "3"
    assert main(again) == 2, "a rerun with --twin-trials 3 must be refused"
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    assert "holds another study" in err, err
    assert (tmp_path / "report.md").read_text() == report
