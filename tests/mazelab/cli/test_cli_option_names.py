"""A refused setting is named as the user gave it: the option as typed on the command line,
the field as written in a file."""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable
from pathlib import Path

import pytest
import yaml

from mazelab.cli.main import main
from mazelab.runs.config import RunConfig


@pytest.mark.parametrize(
    ("argv", "named"),
    [
        (["--camera-profile", "nope"], "field '--camera-profile': no profile 'nope'"),
        (["--noise-scale", "-1"], "field '--noise-scale': -1.0"),
        (["--line-miss", "3"], "field '--line-miss': 3.0"),
        (["--maze", "nowhere"], "field '--maze': unknown maze 'nowhere'"),
        (["--backend", "real"], "field '--port': missing for --backend real"),
    ],
)
def test_run_names_the_option(
    argv: list[str], named: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "run"
    assert main(["run", "--maze", "lab-6x6-6", *argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert named in err, err
    assert err.count("\n") == 1, err
    assert not out.exists(), "a refused run left a folder"


def test_a_field_from_a_resumed_runs_config_keeps_its_file_name(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = tmp_path / "run"
    folder.mkdir()
    data = RunConfig(maze="lab-6x6-6").as_dict()
    data["twin"]["camera_profile"] = "nope"
    (folder / "config.yaml").write_text(yaml.safe_dump(data), encoding="utf-8")
    assert main(["run", "--resume", str(folder)]) == 2
    err = capsys.readouterr().err
    assert f"{folder / 'config.yaml'}: field 'twin.camera_profile': no profile 'nope'" in err, err


def test_simulate_names_the_option(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["simulate", "--maze", "nowhere", "--out", str(tmp_path / "sim")]) == 2
    assert "field '--maze': unknown maze 'nowhere'" in capsys.readouterr().err


@pytest.mark.parametrize(
    "argv",
    [["twin", "serve", "--pty"], ["vision", "check"], ["manual"]],
    ids=["twin serve", "vision check", "manual"],
)
def test_every_command_names_maze_as_typed(
    argv: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main([*argv, "--maze", "nowhere"]) == 2
    err = capsys.readouterr().err
    assert "field '--maze': unknown maze 'nowhere'" in err, err
    assert err.count("\n") == 1, err


def test_a_bad_field_in_a_maze_file_keeps_the_files_name(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("rows: 0\ncols: 6\nstart: [0, 0]\ngoal: [0, 5]\n")
    assert main(["vision", "check", "--maze", str(bad)]) == 2
    err = capsys.readouterr().err
    assert str(bad) in err, err
    assert "--maze" not in err, f"a field of the file, not the option: {err}"


@pytest.mark.parametrize(
    ("argv", "named"),
    [
        (["surfaces", "--maze", "nowhere"], "field '--maze': unknown maze 'nowhere'"),
        (["surfaces", "--roughness-scales", "1,nan"], "field '--roughness-scales': '1,nan'"),
        (["surfaces", "--noise-scale", "-1"], "field '--noise-scale': -1.0"),
        (["transfer", "--maze", "nowhere"], "field '--maze': unknown maze 'nowhere'"),
        (["transfer", "--camera-profile", "nope"], "field '--camera-profile': no profile"),
        (["camera", "--profiles", "ideal,nope"], "field '--profiles': no profile 'nope'"),
        (["camera", "--maze", "nowhere"], "field '--maze': unknown maze 'nowhere'"),
    ],
)
def test_a_study_names_the_option_and_writes_nothing(
    argv: list[str], named: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "study"
    assert main(["study", *argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert named in err, err
    assert err.count("\n") == 1, err
    assert not out.exists(), "a refused study left a folder"


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--maze", "lab-6x6-6", "--seeds", "1", "--trials", "2"],
        ["run", "--maze", "lab-6x6-6", "--trials", "1"],
        ["vision", "check", "--maze", "lab-6x6-6"],
    ],
    ids=["simulate", "run", "vision check"],
)
def test_an_out_folder_that_cannot_be_made_is_refused_before_the_work(
    argv: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    assert main([*argv, "--out", str(blocker / "out")]) == 2
    out, err = capsys.readouterr()
    assert err.startswith(f"mazelab: error: field '--out': cannot make {blocker / 'out'}"), err
    assert err.count("\n") == 1, err
    assert out == "", f"the work ran first: {out!r}"


def test_the_check_of_an_out_folder_leaves_no_folder_behind(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "new" / "deeper" / "sim"
    argv = ["simulate", "--maze", "nowhere", "--out", str(out)]  # refused after the check
    assert main(argv) == 2
    assert "field '--maze'" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == [], "the folders made to check --out were left"


@pytest.mark.parametrize("kind", ["surfaces", "transfer", "camera"])
def test_a_study_folder_that_cannot_be_made_names_out(
    kind: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    assert main(["study", kind, "--out", str(blocker / "study")]) == 2
    err = capsys.readouterr().err
    assert f"field '--out': cannot make {blocker / 'study'}" in err, err
    assert err.count("\n") == 1, err


@pytest.mark.parametrize(
    "given", [["--trials", "50"], ["--alpha", "0.1"], ["--no-fsync"], ["--trial-step-cap", "9"]]
)
def test_a_setting_given_with_resume_is_refused_not_ignored(
    given: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = tmp_path / "run"  # refused before the folder is even read
    assert main(["run", "--resume", str(folder), *given]) == 2
    err = capsys.readouterr().err
    assert f"field '{given[0]}': given with --resume" in err, err
    assert err.count("\n") == 1, err


@pytest.mark.parametrize(
    ("argv", "named"),
    [
        (["run", "--learner", "q", "--planning-steps", "5"],
         "field '--planning-steps': q does not take this parameter"),
        (["simulate", "--learners", "q,q-lambda", "--delta", "3"],
         "field '--delta': none of q, q-lambda takes this parameter"),
    ],
)  # fmt: skip
def test_a_learner_parameter_no_learner_takes_is_refused_not_ignored(
    argv: list[str], named: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    assert main([*argv, "--maze", "lab-6x6-6", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert named in err, err
    assert "--alpha" in err, f"the allowed parameters are not listed: {err}"
    assert not out.exists()


def test_a_parameter_one_of_several_learners_takes_is_applied(tmp_path: Path) -> None:
    out = tmp_path / "sim"
    argv = ["simulate", "--maze", "lab-6x6-6", "--learners", "q,dyna", "--planning-steps", "3",
            "--seeds", "1", "--trials", "2", "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["learners"]["dyna"]["params"] == {"planning_steps": 3}, summary["learners"]
    assert summary["learners"]["q"]["params"] == {}, "q was given a parameter it does not take"


@pytest.mark.parametrize(
    ("argv", "named"),
    [
        (["run", "--port", "/dev/ttyUSB0"], "field '--port': is for --backend real"),
        (["run", "--camera", "1"], "field '--camera': is for --backend real"),
        (["run", "--backend", "real", "--port", "loop://", "--noise-scale", "0.5"],
         "field '--noise-scale': is for --backend twin"),
        (["run", "--backend", "real", "--port", "loop://", "--camera-profile", "webcam"],
         "field '--camera-profile': is for --backend twin"),
        (["run", "--backend", "real", "--port", "loop://", "--interventions", "0"],
         "field '--interventions': given for the real robot without --ask-for-help"),
        (["run", "--ask-for-help"], "field '--ask-for-help': is for --backend real"),
        (["manual", "--port", "/dev/ttyUSB0"], "field '--port': is for --backend real"),
        (["manual", "--backend", "real", "--port", "loop://", "--seed", "3"],
         "field '--seed': is for --backend twin"),
        (["vision", "check", "--camera", "frame.png"], "field '--camera': is for --backend real"),
        (["vision", "check", "--backend", "real", "--camera-profile", "poor"],
         "field '--camera-profile': is for --backend twin"),
    ],
)  # fmt: skip
def test_an_option_the_backend_does_not_use_is_refused_not_ignored(
    argv: list[str], named: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = ["--out", str(tmp_path / "run")] if argv[0] in ("run", "vision") else []
    assert main([*argv, "--maze", "lab-6x6-6", *out]) == 2
    err = capsys.readouterr().err
    assert named in err, err
    assert err.count("\n") == 1, err
    assert not (tmp_path / "run").exists()


def test_reproduce_refuses_an_unknown_maze_before_the_grid_runs(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The twin's mazes are used after the grid's Fig. 5 (hours at the defaults): an unknown
    one is refused first, and nothing is written."""
    out = tmp_path / "reproduce"
    assert main(["reproduce", "--mazes", "lab-6x6-6,nowhere", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "field '--mazes': unknown maze 'nowhere'" in err, err
    assert err.count("\n") == 1, err
    assert not out.exists(), "a refused reproduce left a folder"


def test_ctrl_c_in_a_study_says_what_is_kept_and_how_to_go_on(tmp_path: Path) -> None:
    """What a study's runner reports before Ctrl-C reaches it is what the line says."""
    from mazelab.cli.study import _run_with_bar

    def stopped_after_two(
        study: object,
        out: Path,
        executor: object,
        progress: Callable[[int, int, int, int], None],
        retry_failed: bool,
    ) -> dict[str, object]:
        progress(2, 2, 0, 6)  # done, running, failed, total
        raise KeyboardInterrupt

    args = argparse.Namespace(out=tmp_path / "study", retry_failed=False)
    with pytest.raises(KeyboardInterrupt) as raised:
        _run_with_bar(stopped_after_two, None, args, None)
    assert str(raised.value) == (
        f"2 of 6 finished, kept in {tmp_path / 'study'}: the same command goes on from there"
    )
