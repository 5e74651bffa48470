"""What the workbench remembers between runs, in QSettings (on Linux
``$XDG_CONFIG_HOME/RUTH/RUTH Workbench.conf``): the window's geometry and the arrangement of
its docks, the recent files (File ▸ Open recent), and the last folder of each kind of file
dialog. Documents themselves never live here.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from PySide6.QtCore import QByteArray, QObject, QSettings
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QFileDialog, QMainWindow, QMenu, QWidget

ORGANISATION, DOMAIN, APPLICATION = "RUTH", "ruth-workbench.org", "RUTH Workbench"
RECENT_MAX = 10
STATE_VERSION = 1  # of the dock arrangement: raise it when the docks change
OpenPath = Callable[[Path], None]


def settings() -> QSettings:
    return QSettings(ORGANISATION, APPLICATION)


# -- the window ----------------------------------------------------------------------------

def restore_window(window: QMainWindow) -> bool:
    """Geometry and dock arrangement as last saved; False when there were none."""
    store = settings()
    geometry, state = store.value("window/geometry"), store.value("window/state")
    restored = False
    if isinstance(geometry, QByteArray) and not geometry.isEmpty():
        restored = window.restoreGeometry(geometry)
    if isinstance(state, QByteArray) and not state.isEmpty():
        restored = window.restoreState(state, STATE_VERSION) or restored
    return restored


def save_window(window: QMainWindow) -> None:
    store = settings()
    store.setValue("window/geometry", window.saveGeometry())
    store.setValue("window/state", window.saveState(STATE_VERSION))
    store.sync()


# -- recent files --------------------------------------------------------------------------

def recent_files() -> list[Path]:
    value = settings().value("recent/files", [])
    names: list[object] = ([value] if isinstance(value, str)
                           else list(value) if isinstance(value, (list, tuple)) else [])
    return [Path(n) for n in names if isinstance(n, str) and n]


def add_recent(path: Path) -> list[Path]:
    """``path`` first in the list (once), the list cut to RECENT_MAX; the new list."""
    path = path.resolve()
    kept = [path] + [p for p in recent_files() if p != path]
    store = settings()
    store.setValue("recent/files", [str(p) for p in kept[:RECENT_MAX]])
    store.sync()
    return kept[:RECENT_MAX]


class RecentMenu(QObject):
    """File ▸ Open recent: the recent files that still exist, the newest first."""

    def __init__(self, menu: QMenu, open_path: OpenPath) -> None:
        super().__init__(menu)
        self.menu = menu
        self.open_path = open_path
        menu.aboutToShow.connect(self.refill)
        self.refill()

    def refill(self) -> None:
        self.menu.clear()
        shown = [p for p in recent_files() if p.exists()]
        for k, path in enumerate(shown, 1):
            action = QAction(f"&{k % 10} {path.name}" if k <= 10 else path.name, self.menu)
            action.setToolTip(str(path))
            action.setStatusTip(str(path))
            action.triggered.connect(lambda _c=False, p=path: self.open_path(p))
            self.menu.addAction(action)
        if not shown:
            none = self.menu.addAction("(none yet)")
            none.setEnabled(False)
        self.menu.addSeparator()
        clear = self.menu.addAction("Clear the list")
        clear.triggered.connect(self.clear)

    def clear(self) -> None:
        settings().setValue("recent/files", [])
        self.refill()


# -- last folders --------------------------------------------------------------------------

def last_folder(kind: str) -> str:
    """The folder the last ``kind`` dialog ended in (``open``, ``save``, ``footage``, ...),
    else the user's home."""
    value = settings().value(f"folders/{kind}", "")
    folder = Path(value) if isinstance(value, str) and value else None
    return str(folder) if folder is not None and folder.is_dir() else str(Path.home())


def remember_folder(kind: str, chosen: str | Path) -> None:
    if chosen:
        settings().setValue(f"folders/{kind}", str(Path(chosen).resolve().parent))


def ask_open(parent: QWidget, kind: str, title: str, filter_: str) -> Path | None:
    """An open-file dialog that starts in the last folder of its kind and remembers it."""
    name, _ = QFileDialog.getOpenFileName(parent, title, last_folder(kind), filter_)
    if not name:
        return None
    remember_folder(kind, name)
    return Path(name)


def ask_save(parent: QWidget, kind: str, title: str, filter_: str, name: str = "") -> Path | None:
    """A save dialog in the last folder of its kind (``name`` may be a path or a bare name)."""
    start = name if Path(name).is_absolute() else str(Path(last_folder(kind)) / name)
    chosen, _ = QFileDialog.getSaveFileName(parent, title, start, filter_)
    if not chosen:
        return None
    remember_folder(kind, chosen)
    return Path(chosen)
