"""Side panels: the face parameters at the cursor, the document's markup as text (live, as
edits change it), the problems of the annotation, and the undo and redo actions."""

from __future__ import annotations

from dataclasses import fields

import shiboken6
from PySide6.QtCore import Qt
from PySide6.QtGui import QAction, QBrush, QColor, QFontDatabase, QKeySequence, QShowEvent
from PySide6.QtWidgets import (QDockWidget, QListWidget, QListWidgetItem, QMainWindow,
                               QPlainTextEdit, QTableWidget, QTableWidgetItem, QWidget)

from ruth_engine.face.params import FaceParams
from ruth_engine.markup.model import Markup
from ruth_engine.markup.writer import format_markup
from workbench.qt.model import QtDocument
from workbench.validation import TierProblem

SHOWN = ("brow_inner", "brow_outer", "frown", "smile", "blink", "jaw", "stretch",
         "head_pitch", "head_yaw", "head_roll", "eye_yaw", "eye_pitch")


class FaceTable(QTableWidget):
    """The face parameters (``SHOWN``) at the cursor, following the document; while
    playing, only when :meth:`refresh_now` is called (a few times a second, not every
    frame) and not while hidden (it catches up when shown)."""

    def __init__(self, qdoc: QtDocument, parent: QWidget | None = None) -> None:
        super().__init__(len(SHOWN), 1, parent)
        self.qdoc = qdoc
        self.setHorizontalHeaderLabels(["value"])
        self.setVerticalHeaderLabels(list(SHOWN))
        self.horizontalHeader().setStretchLastSection(True)
        self.verticalHeader().setDefaultSectionSize(20)
        self.setEditTriggers(QTableWidget.EditTrigger.NoEditTriggers)
        for row in range(len(SHOWN)):
            self.setItem(row, 0, QTableWidgetItem(""))
        self.playing = False
        self._stale = True
        qdoc.cursor.connect(self._refresh)
        qdoc.loaded.connect(self._refresh)
        self.refresh_now()

    def set_playing(self, on: bool) -> None:
        self.playing = on

    def showEvent(self, event: QShowEvent) -> None:
        super().showEvent(event)
        if self._stale:
            self.refresh_now()

    def _refresh(self, *_: object) -> None:
        self._stale = True
        if not self.playing:
            self.refresh_now()

    def refresh_now(self, params: FaceParams | None = None) -> None:
        """Show the face at the cursor now (while playing and hidden: when next shown);
        ``params``: that face where the caller has it (while playing: sampled as the
        viewport draws it, which spares the GUI thread an evaluation of the animation)."""
        if self.playing and not self.isVisible():
            return
        self._stale = False
        if params is None:
            doc = self.qdoc.document
            params = doc.face_at(doc.cursor)
        values = {f.name: getattr(params, f.name) for f in fields(FaceParams)}
        for row, name in enumerate(SHOWN):
            item = self.item(row, 0)
            if item is not None:
                item.setText(f"{values[name]:+.3f}")


class MarkupText(QPlainTextEdit):
    """The document's markup as RUTH writes it: read-only, selectable, copyable."""

    def __init__(self, qdoc: QtDocument, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setReadOnly(True)
        self.setFont(QFontDatabase.systemFont(QFontDatabase.SystemFont.FixedFont))
        self.setPlaceholderText("(no markup: a schedule was opened)")
        qdoc.markup.connect(self._show)
        self._show(qdoc.document.markup)

    def _show(self, markup: object) -> None:
        self.setPlainText(format_markup(markup) if isinstance(markup, Markup) else "")


class ProblemList(QListWidget):
    """Every problem of the annotation, where it is and what is wrong; never blocking.
    Clicking one puts the cursor there."""

    def __init__(self, qdoc: QtDocument, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.qdoc = qdoc
        self.setWordWrap(True)
        self.itemClicked.connect(self._go)
        qdoc.problems.connect(self._show)
        self._show(qdoc.document.problems)

    def _show(self, problems: object) -> None:
        self.clear()
        for problem in problems if isinstance(problems, tuple) else ():
            assert isinstance(problem, TierProblem)
            note = problem.is_note
            kind = "" if problem.is_fit else "note: " if note else ""  # (fit: says so)
            item = QListWidgetItem(f"{problem.where()}: {kind}{problem.message}")
            item.setData(Qt.ItemDataRole.UserRole, problem.start)
            item.setForeground(QBrush(QColor(130, 30, 180) if problem.is_fit else
                                      QColor(160, 95, 0) if note else QColor(190, 0, 0)))
            self.addItem(item)
        if not any(not p.is_note for p in problems if isinstance(p, TierProblem)) \
                if isinstance(problems, tuple) else True:
            self.insertItem(0, QListWidgetItem("No problems: the markup is valid."))

    def _go(self, item: QListWidgetItem) -> None:
        start = item.data(Qt.ItemDataRole.UserRole)
        if isinstance(start, float):
            self.qdoc.document.set_cursor(start)


def problem_dock(window: QMainWindow, problems: ProblemList) -> QDockWidget:
    """The problem list in a dock under the window, titled with how many there are."""
    dock = QDockWidget("Problems", window)
    dock.setObjectName("problems-dock")
    dock.setWidget(problems)
    dock.setFeatures(QDockWidget.DockWidgetFeature.DockWidgetMovable
                     | QDockWidget.DockWidgetFeature.DockWidgetFloatable)
    window.addDockWidget(Qt.DockWidgetArea.BottomDockWidgetArea, dock)

    def retitle(found: object) -> None:
        if not shiboken6.isValid(dock):  # the document may outlive its window
            return
        listed = found if isinstance(found, tuple) else ()
        n = sum(not p.is_note for p in listed)
        notes = len(listed) - n
        title = f"Problems ({n})" if n else "Problems"
        dock.setWindowTitle(title + (f", notes ({notes})" if notes else ""))
    problems.qdoc.problems.connect(retitle)
    window.resizeDocks([dock], [90], Qt.Orientation.Vertical)
    return dock


def undo_actions(window: QMainWindow, qdoc: QtDocument) -> tuple[QAction, QAction]:
    """Undo (Ctrl+Z) and redo (Ctrl+Shift+Z, Ctrl+Y), named after the edit they act on."""
    doc = qdoc.document
    undo, redo = QAction("Undo", window), QAction("Redo", window)
    undo.setShortcut(QKeySequence.StandardKey.Undo)
    redo.setShortcuts([QKeySequence("Ctrl+Shift+Z"), QKeySequence("Ctrl+Y")])
    undo.triggered.connect(doc.undo)
    redo.triggered.connect(doc.redo)

    def refresh() -> None:
        history = doc.history
        undo.setEnabled(history.can_undo)
        redo.setEnabled(history.can_redo)
        undo.setToolTip(f"Undo {history.undo_text} (Ctrl+Z)" if history.can_undo else "Undo")
        redo.setToolTip(f"Redo {history.redo_text} (Ctrl+Shift+Z)" if history.can_redo else "Redo")
    qdoc.history.connect(refresh)
    refresh()
    for action in (undo, redo):
        window.addAction(action)
    return undo, redo
