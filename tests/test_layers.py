"""The layers are kept apart by the machine: the engine never imports Qt or the workbench,
and only ruth_engine.render imports OpenGL (so stills and video work headless)."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

ENGINE = Path(__file__).resolve().parents[1] / "ruth_engine"

BLOCKER = """
import importlib.abc, pkgutil, sys, importlib
BLOCKED = {blocked!r}
class Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in BLOCKED:
            raise ImportError("blocked by the layer test: " + name)
        return None
sys.meta_path.insert(0, Block())
import ruth_engine
skip = {skip!r}
for info in pkgutil.walk_packages(ruth_engine.__path__, "ruth_engine."):
    if info.name == "ruth_engine.__main__" or any(info.name.startswith(s) for s in skip):
        continue
    importlib.import_module(info.name)
print("imported")
"""


def _run(blocked: list[str], skip: list[str]) -> subprocess.CompletedProcess[str]:
    code = BLOCKER.format(blocked=blocked, skip=skip)
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)


def test_engine_imports_with_qt_blocked() -> None:
    result = _run(["PySide6", "pyqtgraph", "workbench", "shiboken6"], [])
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "imported"


def test_engine_outside_render_imports_without_opengl() -> None:
    result = _run(["moderngl", "glcontext", "PySide6", "pyqtgraph", "workbench"],
                  ["ruth_engine.render"])
    assert result.returncode == 0, result.stderr


def _imported_modules(path: Path) -> set[str]:
    tree = ast.parse(path.read_text("utf-8"))
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module.split(".")[0])
    return names


def test_only_render_imports_moderngl_and_nothing_imports_qt() -> None:
    for path in ENGINE.rglob("*.py"):
        imported = _imported_modules(path)
        assert not imported & {"PySide6", "pyqtgraph", "workbench"}, path
        if "render" not in path.relative_to(ENGINE).parts:
            assert "moderngl" not in imported, path
