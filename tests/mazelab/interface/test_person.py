"""The person at the terminal as the real robot's lab assistant: what they are asked, what
no answer does, and a run whose person does what they are asked, which is the run of the
twin's own hand, record for record."""

from __future__ import annotations

import io
import json
import re
from pathlib import Path
from typing import TextIO

import cv2
import numpy as np
import pytest

from mazelab.directions import Direction
from mazelab.interface.backends import open_backend
from mazelab.interface.person import PersonAtHand
from mazelab.maze.io import load_maze
from mazelab.runs.config import RunConfig
from mazelab.runs.folder import STEPS
from mazelab.runs.opening import open_run
from mazelab.runs.settings import LabSettings, TwinSettings
from mazelab.runs.summary import RunSummary


def test_the_person_is_told_the_cell_the_way_and_why() -> None:
    asked: list[str] = []

    def answer(prompt: str, out: TextIO) -> str:
        asked.append(prompt)
        return "\n"

    person = PersonAtHand(answer, io.StringIO())
    assert person((2, 5), Direction.E, "8 refusals in a row")
    assert asked == [
        "\nthe robot needs a hand (8 refusals in a row): set it square on cell [2, 5], facing E "
        "(the way its firmware believes), then press Enter (Ctrl-C stops the run, kept): "
    ], asked
    assert person((0, 1), None, "corrections ran out")
    assert "cell [0, 1], then press Enter" in asked[-1], "no way to face before the first reply"
    assert person.asked == 2


def test_no_one_is_asked_to_set_the_robot_on_a_cube(caplog: pytest.LogCaptureFixture) -> None:
    maze = load_maze("lab-6x6-6")
    cube = next(c for c in np.ndindex(maze.rows, maze.cols) if not maze.is_free(c))
    asked: list[str] = []

    def answer(prompt: str, out: TextIO) -> str:
        asked.append(prompt)
        return "\n"

    person = PersonAtHand(answer, io.StringIO(), can_stand=maze.is_free)
    assert not person(cube, Direction.N, "corrections ran out"), "asked for a cube's cell"
    assert asked == [] and "a cube" in caplog.text, (asked, caplog.text)  # noqa: PT018
    assert person(maze.start, Direction.N, "corrections ran out") and len(asked) == 1  # noqa: PT018


def test_no_answer_is_no_hand(caplog: pytest.LogCaptureFixture) -> None:
    def nobody(prompt: str, out: TextIO) -> str:
        raise EOFError

    assert not PersonAtHand(nobody)((1, 1), Direction.N, "corrections ran out")
    assert "no one answers at the terminal" in caplog.text


def test_a_lab_run_asks_a_person_only_when_told_to(tmp_path: Path) -> None:
    frame = tmp_path / "maze.png"
    cv2.imwrite(str(frame), np.zeros((48, 64), np.uint8))
    for ask in (False, True):
        lab = LabSettings(port="loop://", camera=str(frame), ask_for_help=ask)
        backend = open_backend(RunConfig(backend="real", lab=lab), load_maze("lab-6x6-6"))
        try:
            assert isinstance(backend.place, PersonAtHand) is ask, (ask, backend.place)
        finally:
            backend.close()


def _run(config: RunConfig, folder: Path, person: bool) -> tuple[RunSummary, list[str]]:
    """The run of `config` in `folder`, its hand the twin's own or, with `person`, one that
    asks a person, played here by a function that lifts the robot where the prompt says;
    with the prompts made."""
    prompts: list[str] = []
    run = open_run(config, folder)
    world = run.backend.twin.world

    def do_as_asked(prompt: str, out: TextIO) -> str:
        prompts.append(prompt)
        found = re.search(r"cell \[(\d+), (\d+)\], facing ([NESW])", prompt)
        assert found is not None, prompt
        row, col, facing = found.groups()
        world.place_robot((int(row), int(col)), Direction.parse(facing))
        return "\n"

    if person:
        run.loop.corrector.hand.place = PersonAtHand(do_as_asked, can_stand=world.maze.is_free)
    try:
        return run.run(), prompts
    finally:
        run.close()


@pytest.mark.slow
def test_a_person_who_does_as_asked_gives_the_run_of_the_twins_hand(tmp_path: Path) -> None:
    # 5% of tape crossings unseen: this run needs the hand (corrections run out; seed 0's,
    # until 0.28.0, the back-outs' change, rescued)
    config = RunConfig(
        maze="lab-6x6-6", learner="q", trials=10, seed=1, twin=TwinSettings(line_miss=0.05)
    )
    twin, _ = _run(config, tmp_path / "twin", person=False)
    person, prompts = _run(config, tmp_path / "person", person=True)
    assert twin["interventions"] >= 1, "the run needed no hand: it shows nothing"
    assert len(prompts) == person["interventions"] == twin["interventions"], prompts
    assert person["actions_per_trial"] == twin["actions_per_trial"]
    logs = {who: (tmp_path / who / STEPS).read_text().splitlines() for who in ("twin", "person")}
    assert logs["person"] == logs["twin"], "the step logs differ"
    lifts = [json.loads(r) for r in logs["person"] if '"intervention"' in r]
    for lift, prompt in zip(lifts, prompts, strict=True):
        assert f"cell {lift['cell']}" in prompt, (lift, prompt)
