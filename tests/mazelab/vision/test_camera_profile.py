"""Camera profiles: the bundled ones load, and a bad one is refused in one line that names
the file, the field and what is allowed."""

from __future__ import annotations

from pathlib import Path

import pytest

from mazelab.errors import ConfigError
from mazelab.vision.camera_profile import (
    CameraProfile,
    camera_profile_names,
    load_camera_profile,
)


def test_the_bundled_profiles_load_and_ideal_is_the_default_camera() -> None:
    assert {"ideal", "webcam", "poor"} <= set(camera_profile_names())
    assert load_camera_profile("ideal") == CameraProfile()
    webcam = load_camera_profile("webcam")
    assert webcam.tilt_deg > 0 and webcam.jpeg_quality is not None  # noqa: PT018
    assert not webcam.ideal_pose


def test_an_unknown_profile_lists_the_bundled_ones() -> None:
    with pytest.raises(ConfigError, match=r"allowed: .*ideal.*webcam"):
        load_camera_profile("fisheye")


def test_a_bad_field_names_the_file_and_the_field(tmp_path: Path) -> None:
    path = tmp_path / "lab.yaml"
    path.write_text("tilt_deg: 45\n")
    with pytest.raises(ConfigError) as error:
        load_camera_profile(str(path))
    text = str(error.value)
    assert str(path) in text and "tilt_deg" in text and "0..30" in text, text  # noqa: PT018
    path.write_text("blur: 2\n")
    with pytest.raises(ConfigError, match="field 'blur': unknown field"):
        load_camera_profile(str(path))
    path.write_text("k1: strong\n")
    with pytest.raises(ConfigError, match="is not a number"):
        load_camera_profile(str(path))


@pytest.mark.parametrize(
    ("text", "where"),
    [
        ("name: lab\nwidth_px: 320\nblur: 2\n", ":3: field 'blur': unknown field"),
        ("width_px: 320\nheight_px: abc\n", ":2: field 'height_px': 'abc' is not a number"),
        ("k1: 0.1\n\ntilt_deg: 45\n", ":3: field 'tilt_deg': 45"),
        ("roll_deg: 90\nmirrored: 1\n", ":2: field 'mirrored': 1 is not true or false"),
        ("roll_deg: 200\n", ":1: field 'roll_deg': 200"),
        ("blur_px: true\n", ":1: field 'blur_px': True is not a number"),
    ],
    ids=["unknown field", "not a number", "out of range", "not a bool", "roll", "a bool"],
)
def test_a_bad_field_names_its_line(tmp_path: Path, text: str, where: str) -> None:
    path = tmp_path / "lab.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as error:
        load_camera_profile(str(path))
    assert f"{path}{where}" in str(error.value), str(error.value)


def test_aiming_at_the_centre_offsets_the_camera_away_from_its_lean() -> None:
    leaning_east = CameraProfile(tilt_deg=10, tilt_toward_deg=90).aimed_at_centre()
    assert leaning_east.offset_east_m == pytest.approx(-3.048 * 0.17633, rel=1e-3)
    assert abs(leaning_east.offset_north_m) < 1e-9


def test_a_camera_mounted_turned_and_mirroring_loads(tmp_path: Path) -> None:
    path = tmp_path / "turned.yaml"
    path.write_text("roll_deg: -90\nmirrored: true\n")
    profile = load_camera_profile(str(path))
    assert (profile.roll_deg, profile.mirrored, profile.name) == (-90, True, "turned"), profile
    assert not profile.ideal_pose
