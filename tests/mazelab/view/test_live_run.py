"""`mazelab run --view` on the twin: the page in a real browser (headless Chromium, driven by
Playwright) follows the run to its end; a stalled client does not slow or change the run; a
taken port is refused before any folder exists. Screenshots go to test-artifacts/."""

from __future__ import annotations

import json
import os
import shutil
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from mazelab.runs.config import RunConfig
from mazelab.runs.folder import CHECKPOINT, STEPS
from mazelab.runs.launch import start_run
from mazelab.view.server import ViewServer, ViewSource, bind
from tests.conftest import REPO_ROOT
from tests.mazelab.view.conftest import RECORDS, TRIALS, write_folder

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
ARTIFACTS = REPO_ROOT / "test-artifacts"
TIMING_KEYS = ("wall", "seconds", "ms_per", "waited", "timing")


def _browser() -> Any:
    if CHROMIUM is None:
        if os.environ.get("MAZELAB_REQUIRE_BROWSER"):
            pytest.fail("MAZELAB_REQUIRE_BROWSER is set but chromium is missing")
        pytest.skip("no chromium on this machine (CI installs it)")
    return pytest.importorskip("playwright.sync_api")


@pytest.fixture
def page() -> Iterator[Any]:
    api = _browser()
    with api.sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        tab = browser.new_page(viewport={"width": 1300, "height": 1100})
        yield tab
        browser.close()


def _live_url(process: subprocess.Popen[str]) -> str:
    """The URL a `run --view --view-port 0` prints first: the port the system chose, bound
    by the run itself (no port picked here and handed on for another process to take)."""
    assert process.stdout is not None
    for line in process.stdout:
        if line.startswith("live view: "):
            return line.removeprefix("live view: ").strip()
    _, err = process.communicate(timeout=60)
    raise AssertionError(f"the run printed no 'live view:' line (exit {process.returncode}): {err}")


def _mazelab_run(folder: Path, *extra: str) -> subprocess.Popen[str]:
    command = [sys.executable, "-m", "mazelab", "run", "--maze", "lab-6x6-6", "--learner",
               "env-dyna", "--trials", str(TRIALS), "--out", str(folder), *extra]  # fmt: skip
    return subprocess.Popen(
        command, cwd=REPO_ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )


def _q_argmax(folder: Path) -> list[int]:
    """The greedy move per cell straight from checkpoint.json's Q table (env-dyna nests it)."""
    learner = json.loads((folder / CHECKPOINT).read_text("utf-8"))["learner"]
    q = learner["inner"]["q"] if "inner" in learner else learner["q"]
    return [int(np.argmax(row)) for row in q]


def _visited(folder: Path) -> set[str]:
    cells = set()
    for line in (folder / STEPS).read_text("utf-8").splitlines():
        record = json.loads(line)
        if record["kind"] in ("intent", "result"):
            cells.add(",".join(map(str, record["cell"])))
    return cells


def _comparable(summary: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in summary.items() if not any(t in k for t in TIMING_KEYS)}


@pytest.mark.slow
def test_the_live_page_follows_a_twin_run_to_its_end(page: Any, tmp_path: Path) -> None:
    folder = tmp_path / "live"
    process = _mazelab_run(folder, "--view", "--view-port", "0")
    try:
        url = _live_url(process)
        for _ in range(100):  # the server is up before the twin is
            try:
                page.goto(url)
                break
            except Exception:
                time.sleep(0.1)
        page.wait_for_function("document.querySelector('#camera').naturalWidth > 0", timeout=60_000)
        page.screenshot(path=str(_artifact("view-live-during.png")))
        page.wait_for_function(
            f"document.querySelector('#trial').dataset.done == '{TRIALS}'", timeout=120_000
        )
        page.wait_for_selector("body[data-ended='1']", timeout=30_000)
        page.screenshot(path=str(_artifact("view-live-end.png")))
        arrows = page.eval_on_selector_all(
            "path.arrow", "nodes => nodes.map(n => [n.dataset.cell, Number(n.dataset.action)])"
        )
        visited = set(
            page.eval_on_selector_all(
                ".cell.visited, .cell.goal", "ns => ns.map(n => n.dataset.cell)"
            )
        )
        status = page.inner_text("#status")
        markers = _markers(page)
    finally:
        _, err = process.communicate(timeout=120)
    assert process.returncode == 0, err
    assert status == "finished"
    greedy = _q_argmax(folder)
    assert arrows, "no arrows drawn"
    for cell, action in arrows:
        row, col = map(int, cell.split(","))
        best = greedy[row * 6 + col]
        assert action == best, f"cell {cell}: arrow {action}, Q argmax {best}"
    seen = _visited(folder)
    assert seen <= visited | {"0,5"}, f"visited in the log, not on the page: {seen - visited}"
    assert url.startswith("http://127.0.0.1:"), url
    # walked back to the start after the last trial: the camera's cell follows the walk
    assert markers == {"believed": "5,0", "seen": "5,0"}, f"the map ends with {markers}"


def _markers(page: Any) -> dict[str, str]:
    """The cells of the map's two markers: the learner's (believed) and the camera's."""
    return {
        name: page.get_attribute(f"#{name}", "data-cell") or "" for name in ("believed", "seen")
    }


@pytest.mark.slow
def test_a_replay_plays_to_the_last_trial(page: Any, twin_run_folder: Path) -> None:
    server = ViewServer(ViewSource(twin_run_folder), bind("127.0.0.1", 0)).start()
    try:
        page.goto(server.url)
        page.wait_for_selector("#replay:not([hidden])", timeout=30_000)
        slider = page.locator("#slider")
        assert slider.get_attribute("max") == str(TRIALS)
        slider.fill("1")
        page.wait_for_function("document.querySelector('#trial').dataset.done == '1'")
        page.select_option("#speed", "200")
        page.click("#play")
        page.wait_for_function(
            f"document.querySelector('#slider').value == '{TRIALS}' && "
            "document.querySelector('#play').textContent == 'play'", timeout=30_000,
        )  # fmt: skip
        assert page.inner_text("#trial") == f"trial {TRIALS} of {TRIALS}"
        assert "the robot at the end\tservo trim" in page.inner_text("#stats"), (
            f"the stats lack the robot's servo trim: {page.inner_text('#stats')!r}"
        )
        assert "frames are shown live only" in page.inner_text("#camera-note")
        assert _markers(page) == {"believed": "5,0", "seen": "5,0"}, _markers(page)
        page.screenshot(path=str(_artifact("view-replay.png")))
    finally:
        server.stop()


WALK_BACK_TIMED_OUT: list[dict[str, object]] = [
    {"kind": "hello"},
    {"kind": "intent", "trial": 1, "step": 1, "cell": [5, 0], "move": "N", "epsilon": 0.0},
    {"kind": "result", "trial": 1, "step": 1, "outcome": "MOVED", "cell": [4, 0], "seen": [4, 0]},
    {"kind": "return", "cell": [4, 0], "move": "S"},
    {"kind": "return_result", "outcome": "TIMEOUT"},  # in the start, short of its centre
    {"kind": "recentre_needed", "cell": [5, 0], "offset": -0.3},
    {"kind": "recentre", "cell": [5, 0], "move": "N"},
    {"kind": "recentre_result", "outcome": "TIMEOUT"},
    {"kind": "recentre", "cell": [4, 0], "move": "S"},
    {"kind": "recentre_result", "outcome": "MOVED"},
]


@pytest.mark.slow
def test_a_walk_back_that_times_out_in_the_start_leaves_the_markers_there(
    page: Any, tmp_path: Path
) -> None:
    write_folder(tmp_path / "run", WALK_BACK_TIMED_OUT, finished=True)
    server = ViewServer(ViewSource(tmp_path / "run"), bind("127.0.0.1", 0)).start()
    try:
        page.goto(server.url)
        page.wait_for_selector("#replay:not([hidden])", timeout=30_000)
        assert _markers(page) == {"believed": "5,0", "seen": "5,0"}, (
            f"the walk back timed out in the start, and was recentred there: {_markers(page)}"
        )
    finally:
        server.stop()


@pytest.mark.slow
def test_the_stats_name_repairs_and_echoes_only_when_there_were_any(
    page: Any, tmp_path: Path
) -> None:
    write_folder(tmp_path / "quiet", RECORDS, finished=True)
    write_folder(tmp_path / "echoing", RECORDS, finished=True, link={"repaired": 4, "echoes": 9})
    texts = {}
    for name in ("quiet", "echoing"):
        server = ViewServer(ViewSource(tmp_path / name), bind("127.0.0.1", 0)).start()
        try:
            page.goto(server.url)
            page.wait_for_selector("#replay:not([hidden])", timeout=30_000)
            page.wait_for_function("document.querySelectorAll('#stats tbody tr').length > 0")
            texts[name] = page.inner_text("#stats")
        finally:
            server.stop()
    assert "frames repaired (a byte lost)\t4" in texts["echoing"], texts["echoing"]
    assert "own frames heard back (the radio echoes)\t9" in texts["echoing"], texts["echoing"]
    for word in ("repaired", "heard back"):
        assert word not in texts["quiet"], f"a clean link's stats say {word!r}: {texts['quiet']!r}"


@pytest.mark.slow
def test_a_stalled_client_neither_blocks_nor_changes_the_run(tmp_path: Path) -> None:
    plain, _ = start_run(
        RunConfig(maze="lab-6x6-6", learner="env-dyna", trials=TRIALS, seed=0), tmp_path / "plain"
    )
    viewed = tmp_path / "viewed"
    process = _mazelab_run(viewed, "--view", "--view-port", "0")
    port = int(_live_url(process).rstrip("/").rsplit(":", 1)[1])
    stalled = None
    for _ in range(100):
        try:
            stalled = socket.create_connection(("127.0.0.1", port))
            break
        except OSError:
            time.sleep(0.1)
    assert stalled is not None, "the view never listened"
    stalled.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1024)
    stalled.sendall(b"GET /api/events?offset=0 HTTP/1.1\r\nHost: x\r\n\r\n")  # and never reads
    try:
        _, err = process.communicate(timeout=180)
    finally:
        stalled.close()
    assert process.returncode == 0, err
    assert (viewed / STEPS).read_text("utf-8") == (plain / STEPS).read_text("utf-8")
    a = json.loads((plain / "summary.json").read_text("utf-8"))
    b = json.loads((viewed / "summary.json").read_text("utf-8"))
    assert _comparable(a) == _comparable(b)
    assert _q_argmax(plain) == _q_argmax(viewed)
    qa = json.loads((plain / CHECKPOINT).read_text("utf-8"))["learner"]
    qb = json.loads((viewed / CHECKPOINT).read_text("utf-8"))["learner"]
    assert qa == qb, "the learner's state differs with the view"


def test_a_taken_port_exits_2_before_any_folder(tmp_path: Path) -> None:
    taken = socket.socket()
    taken.bind(("127.0.0.1", 0))
    taken.listen(1)
    folder = tmp_path / "never"
    try:
        process = _mazelab_run(folder, "--view", "--view-port", str(taken.getsockname()[1]))
        _, err = process.communicate(timeout=60)
    finally:
        taken.close()
    assert process.returncode == 2
    assert err.count("\n") == 1, err
    assert "--view-port" in err, err
    assert not folder.exists()


@pytest.mark.parametrize("command", ["run", "view"])
def test_without_the_view_extra_a_view_is_one_line_and_exit_2_before_anything(
    tmp_path: Path, command: str
) -> None:
    folder = tmp_path / "never"
    args = {
        "run": ["run", "--maze", "lab-6x6-6", "--learner", "env-dyna", "--trials", "1",
                "--out", str(folder), "--view", "--view-port", "0"],
        "view": ["view", str(tmp_path)],
    }[command]  # fmt: skip
    # the real command, with Starlette unimportable as after a plain `pip install .`
    without_starlette = (
        "import sys; sys.modules['starlette'] = None; from mazelab.cli.main import main; "
        "sys.exit(main(sys.argv[1:]))"
    )
    process = subprocess.run(
        [sys.executable, "-c", without_starlette, *args],
        cwd=REPO_ROOT, capture_output=True, text=True, timeout=60, check=False,
    )  # fmt: skip
    assert process.returncode == 2, process.stderr
    assert process.stderr.count("\n") == 1, f"not one line: {process.stderr}"
    field = "--view" if command == "run" else "view"
    assert f"field '{field}'" in process.stderr, process.stderr
    assert "pip install '.[view]'" in process.stderr, process.stderr
    assert "view" not in process.stdout, f"a view was announced that cannot serve: {process.stdout}"
    assert not folder.exists(), "the run began although its view could not"


def _artifact(name: str) -> Path:
    ARTIFACTS.mkdir(exist_ok=True)
    return ARTIFACTS / name
