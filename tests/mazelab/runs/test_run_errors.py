"""Bad input to `mazelab run` and `mazelab manual`: one line on stderr, exit 2, no folder
from a run that never began, and none left behind that looks complete."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import pytest

from mazelab.cli.main import main
from mazelab.maze.io import load_maze
from twin.world import TwinConfig, TwinWorld

UNREACHABLE = """\
name: walled
cell_size_in: 6
map: |
  ..#G
  .#.#
  ....
  S...
"""


def _fails_in_one_line(argv: list[str], capsys: pytest.CaptureFixture[str], *words: str) -> str:
    assert main(argv) == 2, f"{argv} should exit 2"
    err = capsys.readouterr().err
    assert err.count("\n") == 1, f"expected one line, got {err!r}"
    for word in words:
        assert word in err, f"{word!r} not in {err!r}"
    return err


@pytest.fixture(scope="module")
def maze_video(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A few overhead frames of lab-6x6-6 written as a video: a camera that opens."""
    path = tmp_path_factory.mktemp("video") / "maze.avi"
    world = TwinWorld(load_maze("lab-6x6-6"), TwinConfig(seed=0))
    try:
        frame = world.camera_frame()
    finally:
        world.close()
    writer = cv2.VideoWriter(
        str(path), cv2.VideoWriter.fourcc(*"MJPG"), 5.0, frame.shape[::-1], isColor=False
    )
    for _ in range(5):
        writer.write(frame)
    writer.release()
    return path


def test_unknown_learner(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    _fails_in_one_line(["run", "--learner", "sarsa", "--out", str(out)], capsys, "learner",
                       "sarsa", "q-lambda")  # fmt: skip
    assert not out.exists()


def test_record_to_a_file_that_is_not_a_video(
    tmp_path: Path, capfd: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "run"
    assert main(["run", "--record", str(tmp_path / "out.txt"), "--out", str(out)]) == 2
    err = capfd.readouterr().err  # capfd: OpenCV would write its warnings to fd 2
    assert err.count("\n") == 1, f"expected one line and no OpenCV warning, got {err!r}"
    assert "field '--record'" in err
    assert ".mp4" in err
    assert not out.exists()


def test_unreachable_maze(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    maze = tmp_path / "walled.yaml"
    maze.write_text(UNREACHABLE)
    out = tmp_path / "run"
    _fails_in_one_line(["run", "--maze", str(maze), "--out", str(out)], capsys, "walled.yaml",
                       "unreachable")  # fmt: skip
    assert not out.exists()


def test_real_backend_needs_a_port(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    _fails_in_one_line(["run", "--backend", "real", "--out", str(out)], capsys, "port")
    assert not out.exists()


def test_missing_serial_port(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    _fails_in_one_line(["run", "--backend", "real", "--port", "/dev/ttyNOPE0", "--out",
                        str(out)], capsys, "/dev/ttyNOPE0", "does not exist")  # fmt: skip
    assert not out.exists()


def test_camera_that_does_not_open(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    _fails_in_one_line(["run", "--backend", "real", "--port", "loop://", "--camera",
                        str(tmp_path / "none.mp4"), "--out", str(out)], capsys,
                       "--camera", "does not open")  # fmt: skip
    assert not out.exists()


def test_snapshot_camera_that_does_not_answer(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _fails_in_one_line(["run", "--backend", "real", "--port", "loop://", "--camera",
                        "snapshot:http://127.0.0.1:9/frame.png", "--out", str(tmp_path / "r")],
                       capsys, "snapshot URL", "does not answer")  # fmt: skip


@pytest.mark.slow  # the client's retries run out at 300 baud: seconds
def test_robot_that_does_not_answer(
    maze_video: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "run"
    # loop:// echoes the host's own frames back: nothing ever answers as the robot
    _fails_in_one_line(["run", "--backend", "real", "--maze", "lab-6x6-6", "--port", "loop://",
                        "--camera", str(maze_video), "--out", str(out)], capsys,
                       "does not answer")  # fmt: skip
    assert not out.exists(), "a run that never started must leave no folder"


def test_out_folder_that_is_not_empty(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "keep.txt").write_text("precious")
    _fails_in_one_line(["run", "--out", str(tmp_path)], capsys, "not empty")
    assert (tmp_path / "keep.txt").read_text() == "precious"


def test_resume_of_a_folder_that_is_no_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _fails_in_one_line(["run", "--resume", str(tmp_path)], capsys, "config.yaml")


@pytest.mark.slow
def test_manual_without_an_answering_robot(
    maze_video: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _fails_in_one_line(["manual", "--backend", "real", "--maze", "lab-6x6-6", "--port",
                        "loop://", "--camera", str(maze_video)], capsys,
                       "does not answer")  # fmt: skip


def test_a_run_the_robot_stops_answering_says_which_folder_to_resume(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """15% of the link's bytes lost: after a few steps a MOVE gets no answer through all its
    retries. The line says so, and which folder `--resume` continues."""
    out = tmp_path / "run"
    argv = ["run", "--maze", "lab-6x6-6", "--trials", "5", "--byte-loss", "0.15",
            "--checkpoint-every", "2", "--out", str(out)]  # fmt: skip
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert err.startswith("mazelab: error: robot does not answer: no answer to MOVE"), err
    assert err.endswith(f"; the run is kept: mazelab run --resume {out}"), err
    assert (out / "checkpoint.json").exists(), "the folder it names can be resumed"


def test_a_run_stopped_before_its_first_checkpoint_keeps_its_step_log(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The same lost link, with no checkpoint by then: the folder stays with the step log of
    every command up to the one that got no answer, and a resume starts the run over — the
    same seed, so the same steps and the same failure."""
    out = tmp_path / "run"
    argv = ["run", "--maze", "lab-6x6-6", "--trials", "5", "--byte-loss", "0.15",
            "--checkpoint-every", "1000", "--out", str(out)]  # fmt: skip
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert err.startswith("mazelab: error: robot does not answer: no answer to MOVE"), err
    assert err.endswith(
        f"the run is kept, before its first checkpoint: mazelab run --resume {out} starts it over"
    ), err
    assert not (out / "checkpoint.json").exists(), "the run was meant to stop before one"
    first = (out / "steps.jsonl").read_text().splitlines()
    last = json.loads(first[-1])
    assert last["kind"] == "intent", f"the step log does not end on a command: {last}"
    assert last["move"] in "NESW", f"the step log does not end on a MOVE: {last}"
    assert main(["run", "--resume", str(out)]) == 2
    again = capsys.readouterr().err.strip().splitlines()[-1]
    assert again == err, f"the run started over differently: {again}"
    assert (out / "steps.jsonl").read_text().splitlines() == first, (
        "the step log of the run started over differs from the first one's"
    )
