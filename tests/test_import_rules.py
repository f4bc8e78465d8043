"""The layering the README's architecture promises, read from the source with `ast`.

- `learners/` imports numpy, the standard library and itself only;
- nothing in `mazelab/` imports `twin/` or `hardware/`, except the backend registry, lazily;
- OpenCV only in `mazelab/vision/` (the twin's and the lab's camera live outside the core);
- only `mazelab/cli/` parses arguments or prints;
- at most 10 modules directly in `mazelab/`, none in the core over 300 lines.
"""

from __future__ import annotations

import ast
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.conftest import REPO_ROOT

CORE = REPO_ROOT / "mazelab"
REGISTRY = CORE / "interface" / "backends.py"
MAX_TOP_MODULES = 10
MAX_MODULE_LINES = 300


def sources(folder: Path) -> list[Path]:
    return sorted(folder.rglob("*.py"))


def imports(path: Path) -> Iterator[tuple[str, bool, int]]:
    """(top-level package name, imported inside a function?, line) for each import in `path`."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    lazy_lines: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            lazy_lines.update(
                n.lineno for n in ast.walk(node) if isinstance(n, ast.Import | ast.ImportFrom)
            )
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name.split(".")[0], node.lineno in lazy_lines, node.lineno
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.module.split(".")[0], node.lineno in lazy_lines, node.lineno


def rel(path: Path) -> str:
    return str(path.relative_to(REPO_ROOT))


def test_learners_import_numpy_and_the_standard_library_only() -> None:
    allowed = {"numpy", "learners", "__future__"} | set(sys.stdlib_module_names)
    bad = [
        f"{rel(p)}:{line} imports {name}"
        for p in sources(REPO_ROOT / "learners")
        for name, _, line in imports(p)
        if name not in allowed
    ]
    assert not bad, "learners/ may import numpy only: " + "; ".join(bad)


def test_core_reaches_twin_and_hardware_only_through_the_registry_lazily() -> None:
    bad = []
    for path in sources(CORE):
        for name, lazy, line in imports(path):
            if name in {"twin", "hardware"} and not (path == REGISTRY and lazy):
                bad.append(f"{rel(path)}:{line} imports {name}")
    assert not bad, "only mazelab/interface/backends.py may import the adapters: " + "; ".join(bad)


def test_the_registry_does_reach_the_adapters() -> None:
    names = {name for name, lazy, _ in imports(REGISTRY) if lazy}
    assert {"twin", "hardware"} <= names, f"the registry's lazy imports: {sorted(names)}"


def test_opencv_only_in_vision() -> None:
    bad = [
        f"{rel(p)}:{line}"
        for p in sources(CORE)
        for name, _, line in imports(p)
        if name == "cv2" and "vision" not in p.relative_to(CORE).parts[:1]
    ]
    assert not bad, "cv2 outside mazelab/vision: " + "; ".join(bad)


def _argparse_or_print(path: Path) -> list[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found = [
        f"{rel(path)}:{line} imports argparse" for n, _, line in imports(path) if n == "argparse"
    ]
    found += [
        f"{rel(path)}:{node.lineno} calls print"
        for node in ast.walk(tree)
        if isinstance(node, ast.Call)
        and isinstance(node.func, ast.Name)
        and node.func.id == "print"
    ]
    return found


def test_only_the_cli_parses_arguments_or_prints() -> None:
    bad = [
        hit
        for p in sources(CORE)
        if p.relative_to(CORE).parts[0] != "cli"
        for hit in _argparse_or_print(p)
    ]
    assert not bad, "argument parsing and printing belong to mazelab/cli: " + "; ".join(bad)


def test_the_cli_does_parse_arguments() -> None:
    assert _argparse_or_print(CORE / "cli" / "main.py"), "the checker found no argparse in the CLI"


def test_few_modules_at_the_top_of_the_core() -> None:
    top = sorted(p.name for p in CORE.glob("*.py") if p.name not in {"__init__.py", "__main__.py"})
    assert len(top) <= MAX_TOP_MODULES, f"{len(top)} modules flat in mazelab/: {top}"


@pytest.mark.parametrize("path", sources(CORE), ids=rel)
def test_core_modules_are_small(path: Path) -> None:
    lines = len(path.read_text(encoding="utf-8").splitlines())
    assert lines <= MAX_MODULE_LINES, f"{rel(path)} has {lines} lines (at most {MAX_MODULE_LINES})"


@pytest.mark.parametrize(
    "package", sorted(p.parent for p in CORE.glob("*/__init__.py")), ids=lambda p: p.name
)
def test_every_subpackage_says_what_it_owns(package: Path) -> None:
    doc = ast.get_docstring(ast.parse((package / "__init__.py").read_text(encoding="utf-8")))
    assert doc is not None, f"{rel(package)}/__init__.py has no docstring"
    assert len(doc) > 80, f"{rel(package)}/__init__.py needs a paragraph on what it owns"
