"""Building the firmware core for the twin: cached by its sources, one line without a compiler."""

from __future__ import annotations

from pathlib import Path

import pytest

from mazelab.errors import DeviceError
from twin import core_build


def test_without_a_compiler_the_error_names_what_to_install(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setenv("MAZELAB_CACHE", str(tmp_path))  # nothing cached: it must build
    monkeypatch.setattr("twin.core_build.shutil.which", lambda _name: None)
    with pytest.raises(DeviceError, match=r"no C compiler .* apt-get install gcc") as info:
        core_build.library_path()
    assert "\n" not in str(info.value)
    assert not list(tmp_path.glob("*.so")), "nothing half-built is left in the cache"


def test_the_build_is_cached_under_the_hash_of_its_sources(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setenv("MAZELAB_CACHE", str(tmp_path))
    built = core_build.library_path()
    assert built.name == f"mazefw-{core_build.source_hash()}.so"
    assert built.stat().st_size > 10_000
    assert core_build.library_path() == built, "a second call reuses the build"


def test_a_cache_that_cannot_be_made_is_one_line_naming_the_variable(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    monkeypatch.setenv("MAZELAB_CACHE", str(blocker / "cache"))  # below a file: mkdir fails
    with pytest.raises(DeviceError, match="set MAZELAB_CACHE to a folder") as info:
        core_build.library_path()
    assert str(blocker / "cache") in str(info.value)
    assert "\n" not in str(info.value)
