"""The wheel carries the assets: a plain (non-editable) install finds the bundled mazes and
the web view's page."""

from __future__ import annotations

import os
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

import mazelab
from mazelab.cli.main import main
from tests.conftest import REPO_ROOT

PROBE = """
import mazelab, assets
from mazelab.maze.io import bundled_maze_names, load_maze, resolve_maze_path
print(mazelab.__file__)
print(resolve_maze_path("lab-15x15"))
print(",".join(bundled_maze_names()))
print(len(load_maze("lab-15x15").obstacles))
from importlib import resources
page = resources.files("mazelab.view").joinpath("static")
print(",".join(sorted(p.name for p in page.iterdir())))
"""


@pytest.mark.slow
def test_assets_load_from_an_installed_wheel(tmp_path: Path) -> None:
    wheel_dir = tmp_path / "wheel"
    target = tmp_path / "site"
    build = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(wheel_dir), "."],
        cwd=REPO_ROOT,
        capture_output=True,
        text=True,
        check=False,
    )
    assert build.returncode == 0, f"wheel build failed: {build.stderr[-2000:]}"
    (wheel,) = wheel_dir.glob("mazelab-*.whl")
    install = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "--no-deps",
            "-q",
            "--target",
            str(target),
            str(wheel),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert install.returncode == 0, f"install failed: {install.stderr[-2000:]}"
    env = {**os.environ, "PYTHONPATH": str(target)}
    probe = subprocess.run(
        [sys.executable, "-c", PROBE],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )
    assert probe.returncode == 0, probe.stderr
    module_file, maze_file, names, obstacles, page = probe.stdout.split()
    assert module_file.startswith(str(target)), f"imported {module_file}, not the installed copy"
    assert maze_file.startswith(str(target)), f"maze resolved to {maze_file}, not inside the wheel"
    assert {"dyna-18x12", "lab-15x15", "lab-6x6-6", "lab-6x6-12"} <= set(names.split(","))
    assert obstacles == "28"
    assert page == "index.html,view.css,view.js", f"the web view's page in the wheel: {page}"


def test_version_is_one_number_everywhere(capsys: pytest.CaptureFixture[str]) -> None:
    """`mazelab --version`, `mazelab.__version__`, pyproject.toml and the CHANGELOG's newest
    section name the same version."""
    project = tomllib.loads((REPO_ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    version = project["project"]["version"]
    assert mazelab.__version__ == version, f"__version__ {mazelab.__version__}, pyproject {version}"
    with pytest.raises(SystemExit) as exited:
        main(["--version"])
    assert exited.value.code == 0
    assert capsys.readouterr().out == f"mazelab {version}\n"
    changelog = (REPO_ROOT / "CHANGELOG.md").read_text(encoding="utf-8")
    newest = next(line for line in changelog.splitlines() if line.startswith("## "))
    assert newest.startswith(f"## {version} "), f"the CHANGELOG's newest section is {newest!r}"
