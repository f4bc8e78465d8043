"""List options: commas, spaces or both, as the design's examples write them."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from mazelab.cli.lists import list_items
from mazelab.cli.main import main


@pytest.mark.parametrize(
    ("values", "items"),
    [
        ("smooth,rough,mixed", ("smooth", "rough", "mixed")),
        (["smooth", "rough"], ("smooth", "rough")),
        (["smooth,rough", "mixed"], ("smooth", "rough", "mixed")),
        (["q, dyna", ",", "env-q,"], ("q", "dyna", "env-q")),
    ],
)
def test_list_items_split_on_commas_and_spaces(
    values: str | list[str], items: tuple[str, ...]
) -> None:
    assert list_items(values) == items


def test_simulate_takes_learners_separated_by_spaces(tmp_path: Path) -> None:
    out = tmp_path / "sim"
    argv = ["simulate", "--maze", "lab-6x6-6", "--learners", "q", "dyna", "--seeds", "1",
            "--trials", "5", "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert list(summary["learners"]) == ["q", "dyna"]


def test_study_names_an_unknown_surface_given_with_spaces(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["study", "surfaces", "--surfaces", "smooth", "glass", "--out", str(tmp_path / "s")]
    assert main(argv) == 2
    assert "unknown surface 'glass'" in capsys.readouterr().err
    assert not (tmp_path / "s").exists(), "nothing written for a refused study"
