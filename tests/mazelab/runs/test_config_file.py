"""config.yaml: the twin's and the lab's settings in their own sections, read back as they
were written; 0.10.0's flat layout still reads, to the same config; a bad field is named as
the file has it, in one line."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pytest
import yaml

from mazelab.errors import ConfigError
from mazelab.runs.config import LAB_FIELDS, TWIN_FIELDS, RunConfig
from mazelab.runs.settings import LabSettings, TwinSettings

CONFIG = RunConfig(
    maze="lab-6x6-6", learner="env-dyna", trials=3, seed=4, baud=1200, checkpoint_every=9,
    twin=TwinSettings(noise_scale=0.5, surface="rough", drift=0.01, line_miss=0.02,
                      byte_loss=0.001, reboots=0.01, camera_profile="webcam"),
    lab=LabSettings(port="/dev/ttyUSB0", camera="2"),
)  # fmt: skip


def _write(path: Path, data: dict[str, Any]) -> Path:
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


def _flat(config: RunConfig) -> dict[str, Any]:
    """`config` as 0.10.0 wrote it: every setting at the top level."""
    data = config.as_dict()
    return {**{k: v for k, v in data.items() if k not in ("twin", "lab")},
            **data["twin"], **data["lab"]}  # fmt: skip


def test_the_twin_and_the_lab_have_their_own_sections(tmp_path: Path) -> None:
    path = tmp_path / "config.yaml"
    CONFIG.write(path)
    data = yaml.safe_load(path.read_text())
    assert set(data["twin"]) == set(TWIN_FIELDS), "every twin setting under twin:"
    assert set(data["lab"]) == set(LAB_FIELDS), "every lab setting under lab:"
    assert not set(data) & (set(TWIN_FIELDS) | set(LAB_FIELDS)), "none at the top level too"
    assert RunConfig.read(path) == CONFIG


def test_a_flat_config_of_0_10_reads_to_the_same_config(tmp_path: Path) -> None:
    path = _write(tmp_path / "config.yaml", {**_flat(CONFIG), "firmware": "core 1.3"})
    assert RunConfig.read(path) == CONFIG


def test_the_command_lines_flat_settings_are_grouped() -> None:
    assert RunConfig.from_flat(_flat(CONFIG)) == CONFIG


@pytest.mark.parametrize(
    ("change", "named"),
    [
        (lambda d: d["twin"].update(drift=0.7), "field 'twin.drift': 0.7"),
        (lambda d: d["twin"].update(reboots=1.5), "field 'twin.reboots': 1.5"),
        (lambda d: d["twin"].update(camera_profile="nope"),
         "field 'twin.camera_profile': no profile 'nope'"),
        (lambda d: d["twin"].update(colour="red"), "field 'twin.colour': unknown key"),
        (lambda d: d["lab"].update(speed=3), "field 'lab.speed': unknown key"),
        (lambda d: d.update(twin=[1, 2]), "field 'twin': expected a mapping"),
        (lambda d: d.update(drift=0.01), "field 'drift': given twice"),
        (lambda d: d.update(trials=0), "field 'trials': 0"),
        (lambda d: d.update(max_steps_per_trial=0), "field 'max_steps_per_trial': 0"),
        (lambda d: d.update(max_corrections=-1), "field 'max_corrections': -1"),
        (lambda d: d.update(link_retries=-1), "field 'link_retries': -1"),
    ],
    ids=["out of range", "reboots out of range", "unknown profile", "unknown twin key",
         "unknown lab key", "not a mapping", "given twice", "top-level field", "step cap",
         "corrections", "link retries"],
)  # fmt: skip
def test_a_bad_field_is_named_as_the_file_has_it(change: Any, named: str, tmp_path: Path) -> None:
    data = CONFIG.as_dict()
    change(data)
    path = _write(tmp_path / "config.yaml", data)
    with pytest.raises(ConfigError, match=re.escape(f"{path}: {named}")) as raised:
        RunConfig.read(path)
    assert "\n" not in str(raised.value), "one line"


def test_a_bad_field_of_a_flat_config_keeps_its_flat_name(tmp_path: Path) -> None:
    path = _write(tmp_path / "config.yaml", {**_flat(CONFIG), "line_miss": 2.0})
    with pytest.raises(ConfigError, match=re.escape(f"{path}: field 'line_miss': 2.0")):
        RunConfig.read(path)


def test_settings_given_as_a_dict_are_refused_in_one_line() -> None:
    with pytest.raises(
        ConfigError, match=re.escape("field 'twin': a dict (allowed: a TwinSettings)")
    ):
        RunConfig(twin={"drift": 0.01})  # type: ignore[arg-type]
