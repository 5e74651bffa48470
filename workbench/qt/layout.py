"""The window's panes as dock widgets: RUTH's face, the footage, the face at the cursor and
the markup around the timeline. Each can be resized, moved to another side, tabbed with
another, or detached into a window of its own; View ▸ Layout puts face and footage side by
side or one above the other, and the arrangement is saved with the window (QSettings,
workbench.qt.settings).
"""

from __future__ import annotations

from dataclasses import dataclass

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QDockWidget, QMainWindow, QWidget

from workbench.qt.footage import FootagePanel

MIN_FACE_WIDTH = 320  # px: the face and the footage each, at 1440x900 side by side
FACE_WIDTH = 540  # px: the face alone at first
PAIR_WIDTH = 380  # px: the face and the footage each, side by side
RIGHT = Qt.DockWidgetArea.RightDockWidgetArea


@dataclass
class Docks:
    face: QDockWidget
    footage: QDockWidget
    table: QDockWidget
    markup: QDockWidget

    def all(self) -> tuple[QDockWidget, ...]:
        return (self.face, self.footage, self.table, self.markup)


def _dock(window: QMainWindow, title: str, name: str, widget: QWidget) -> QDockWidget:
    dock = QDockWidget(title, window)
    dock.setObjectName(name)  # saveState() keys the arrangement by it
    dock.setWidget(widget)
    dock.setFeatures(QDockWidget.DockWidgetFeature.DockWidgetMovable
                     | QDockWidget.DockWidgetFeature.DockWidgetFloatable
                     | QDockWidget.DockWidgetFeature.DockWidgetClosable)
    return dock


def make_docks(window: QMainWindow, face: QWidget, footage: FootagePanel, table: QWidget,
               markup: QWidget) -> Docks:
    window.setDockNestingEnabled(True)
    face.setMinimumWidth(MIN_FACE_WIDTH)
    footage.setMinimumWidth(MIN_FACE_WIDTH)
    docks = Docks(_dock(window, "RUTH", "face-dock", face),
                  _dock(window, "Footage", "footage-dock", footage),
                  _dock(window, "Face at cursor", "face-table-dock", table),
                  _dock(window, "Markup", "markup-dock", markup))
    arrange(window, docks, side_by_side=True)
    footage.footage.opened.connect(lambda path: _footage_opened(window, docks, path))
    return docks


def _footage_opened(window: QMainWindow, docks: Docks, path: object) -> None:
    shown = path is not None
    if shown and not docks.footage.isVisible() and not docks.footage.isFloating():
        docks.footage.show()
        if window.dockWidgetArea(docks.footage) == window.dockWidgetArea(docks.face):
            window.resizeDocks([docks.face, docks.footage], [PAIR_WIDTH, PAIR_WIDTH],
                               Qt.Orientation.Horizontal)
    elif not shown:
        docks.footage.hide()


def arrange(window: QMainWindow, docks: Docks, side_by_side: bool) -> None:
    """The default arrangement: face and footage at the top right (side by side, or the
    face above the footage), the face table and the markup tabbed below them."""
    for dock in docks.all():
        dock.setFloating(False)
        window.removeDockWidget(dock)
    window.addDockWidget(RIGHT, docks.face)
    orientation = Qt.Orientation.Horizontal if side_by_side else Qt.Orientation.Vertical
    window.splitDockWidget(docks.face, docks.footage, orientation)
    window.splitDockWidget(docks.face, docks.table, Qt.Orientation.Vertical)
    window.tabifyDockWidget(docks.table, docks.markup)
    docks.table.raise_()
    for dock in (docks.face, docks.table, docks.markup):
        dock.show()
    with_footage = docks.footage.widget().footage.path is not None  # type: ignore[attr-defined]
    docks.footage.setVisible(with_footage)
    window.resizeDocks([docks.face, docks.table], [560, 240], Qt.Orientation.Vertical)
    widths = [PAIR_WIDTH, PAIR_WIDTH] if with_footage and side_by_side else [FACE_WIDTH]
    window.resizeDocks([docks.face, docks.footage][:len(widths)], widths,
                       Qt.Orientation.Horizontal)
