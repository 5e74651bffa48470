"""pyqtgraph imported without making every Qt class at once (issue 14, start-up).

PySide6 makes a module's classes on first use. pyqtgraph 0.14's Qt layer copies every name
of QtCore, QtGui and QtWidgets into mirror modules of its own when it is imported
(``pyqtgraph.Qt._copy_attrs``), and so makes all of them at once, about 1500 classes: 0.1-0.15
s of CPU, a tenth of the workbench's start. Here the mirrors are made first and answer each
name from PySide6's module on first use (and keep it), and while ``pyqtgraph.Qt`` is
executed the three PySide6 modules list no names, so the copy finds nothing to copy.
pyqtgraph reads its Qt names as before; only when each class is made changes.

``install()`` (called by ``workbench.qt``, so that the window, the tests and every tool
import pyqtgraph the same way) does nothing once pyqtgraph is imported, and a pyqtgraph whose
Qt layer has no such mirror modules is imported as it is.
"""

from __future__ import annotations

import importlib.abc
import importlib.machinery
import sys
import types
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

QT_MODULES = ("QtCore", "QtGui", "QtWidgets")
QT_SHIM = "pyqtgraph.Qt"


def install() -> None:
    if QT_SHIM in sys.modules or any(isinstance(f, _Finder) for f in sys.meta_path):
        return
    sys.meta_path.insert(0, _Finder())


class _Finder(importlib.abc.MetaPathFinder):
    def find_spec(self, fullname: str, path: Sequence[str] | None,
                  target: types.ModuleType | None = None) -> importlib.machinery.ModuleSpec | None:
        if fullname != QT_SHIM:
            return None
        sys.meta_path.remove(self)  # once
        spec = importlib.machinery.PathFinder.find_spec(fullname, path)
        if spec is not None and isinstance(spec.loader, importlib.abc.Loader) \
                and _has_mirrors(spec):
            spec.loader = _Loader(spec.loader)
        return spec


def _has_mirrors(spec: importlib.machinery.ModuleSpec) -> bool:
    """Whether this pyqtgraph's Qt layer is the one with mirror modules of its own (0.14's:
    ``pyqtgraph/Qt/QtCore/__init__.py`` and the like, empty files); any other is imported
    as it is."""
    for folder in spec.submodule_search_locations or ():
        mirrors = [Path(folder) / name / "__init__.py" for name in QT_MODULES]
        if all(m.is_file() and m.stat().st_size < 200 for m in mirrors):
            return True
    return False


class _Loader(importlib.abc.Loader):
    """pyqtgraph.Qt's own loader, executing it with the mirrors in place."""

    def __init__(self, loader: importlib.abc.Loader) -> None:
        self._loader = loader

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> types.ModuleType | None:
        return self._loader.create_module(spec)

    def exec_module(self, module: types.ModuleType) -> None:
        with _mirrored():
            self._loader.exec_module(module)

    def __getattr__(self, name: str) -> Any:  # get_source, get_filename, ... as the loader's
        return getattr(self._loader, name)


@contextmanager
def _mirrored() -> Iterator[None]:
    import PySide6.QtCore
    import PySide6.QtGui
    import PySide6.QtWidgets

    sources = {"QtCore": PySide6.QtCore, "QtGui": PySide6.QtGui, "QtWidgets": PySide6.QtWidgets}
    for name, source in sources.items():
        sys.modules.setdefault(f"{QT_SHIM}.{name}", _mirror(f"{QT_SHIM}.{name}", source))
    listed = {name: source.__dict__.get("__dir__") for name, source in sources.items()}
    try:
        for source in sources.values():
            setattr(source, "__dir__", _no_names)
        yield
    finally:
        for name, source in sources.items():
            own = listed[name]
            if own is None:
                delattr(source, "__dir__")
            else:
                setattr(source, "__dir__", own)


def _no_names() -> list[str]:
    return []


def _mirror(name: str, source: types.ModuleType) -> types.ModuleType:
    """A module answering each name from ``source`` on first use, and keeping it."""
    mirror = types.ModuleType(name)

    def forward(attr: str) -> Any:
        value = getattr(source, attr)
        setattr(mirror, attr, value)
        return value

    def names() -> list[str]:
        return sorted(set(dir(source)) | set(mirror.__dict__))

    setattr(mirror, "__getattr__", forward)  # (PEP 562: asked for a name it lacks)
    setattr(mirror, "__dir__", names)
    return mirror
