"""A trial that never reaches the goal stops the run at the loop's step cap, kept: raised
in its config.yaml, a resume goes on from the last checkpoint."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from mazelab.cli.main import main
from mazelab.interface.loop import TrialStepLimitError
from mazelab.runs.config import RunConfig
from mazelab.runs.launch import start_run


def _results(folder: Path) -> list[dict[str, object]]:
    lines = (folder / "steps.jsonl").read_text().splitlines()
    return [r for r in map(json.loads, lines) if r["kind"] == "result"]


@pytest.mark.slow
def test_a_trial_out_of_steps_stops_the_run_and_a_higher_cap_resumes_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "run"
    config = RunConfig(
        maze="lab-6x6-6",
        trials=1,
        seed=0,
        fsync=False,
        max_steps_per_trial=3,
        checkpoint_every=1,
    )  # fmt: skip  (no path to lab-6x6-6's goal is 3 steps short)
    with pytest.raises(TrialStepLimitError, match=r"trial 1 has not reached the goal in 3 steps"):
        start_run(config, out)
    assert len(_results(out)) == 3, "the run should stop on its third step's result"
    assert json.loads((out / "checkpoint.json").read_text())["loop"]["steps_in_trial"] == 2
    settings = yaml.safe_load((out / "config.yaml").read_text())
    settings["max_steps_per_trial"] = 5
    (out / "config.yaml").write_text(yaml.safe_dump(settings))
    assert main(["run", "--resume", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert "trial 1 has not reached the goal in 5 steps" in err, err
    assert err.endswith(f"; the run is kept: mazelab run --resume {out}"), err
    steps = [r["step"] for r in _results(out)]
    assert steps == [1, 2, 3, 4, 5], (
        f"the resume should cut the log back to step 2's checkpoint and stop at 5: {steps}"
    )


@pytest.mark.slow
def test_the_step_cap_given_on_the_command_line_is_the_loops_not_the_learners(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The loop's limits given as options reach the run's config.yaml; the step cap stops
    the run, where the learner's cap of that name would only give an attempt up."""
    out = tmp_path / "run"
    argv = ["run", "--maze", "lab-6x6-6", "--learner", "env-dyna", "--trials", "1"]
    argv += ["--max-corrections", "5", "--link-retries", "3", "--interventions", "1"]
    assert main([*argv, "--trial-step-cap", "2", "--no-fsync", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert "trial 1 has not reached the goal in 2 steps" in err, err
    settings = yaml.safe_load((out / "config.yaml").read_text())
    assert settings["max_steps_per_trial"] == 2, settings
    limits = {k: settings[k] for k in ("max_corrections", "link_retries", "interventions")}
    assert limits == {"max_corrections": 5, "link_retries": 3, "interventions": 1}, limits
    assert "max_steps_per_trial" not in settings["overrides"], (
        f"--trial-step-cap reached the learner: {settings['overrides']}"
    )
    assert len(_results(out)) == 2, "the run should stop on its second step's result"


@pytest.mark.slow
def test_a_link_with_no_retries_left_stops_at_its_first_silence_and_more_retries_resume_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`--link-retries 0` over a link that loses 5% of its bytes: the first command left
    unanswered stops the run, kept. With more retries written into its config.yaml, the
    resume gets through."""
    out = tmp_path / "run"
    argv = ["run", "--maze", "lab-6x6-6", "--learner", "env-dyna", "--trials", "1"]
    argv += ["--byte-loss", "0.05", "--link-retries", "0", "--no-fsync", "--out", str(out)]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert "robot does not answer: no answer to" in err, err
    assert "after 1 tries (1 silent)" in err, err
    settings = yaml.safe_load((out / "config.yaml").read_text())
    assert settings["link_retries"] == 0, settings
    settings["link_retries"] = 40
    (out / "config.yaml").write_text(yaml.safe_dump(settings))
    assert main(["run", "--resume", str(out)]) == 0, capsys.readouterr().err
    assert json.loads((out / "summary.json").read_text())["trials"] == 1
