"""Side panels: the face parameters at the cursor, and the document's markup as text."""

from __future__ import annotations

from dataclasses import fields

from PySide6.QtGui import QFontDatabase
from PySide6.QtWidgets import QPlainTextEdit, QTableWidget, QTableWidgetItem, QWidget

from ruth_engine.face.params import FaceParams
from ruth_engine.markup.model import Markup
from ruth_engine.markup.writer import format_markup
from workbench.qt.model import QtDocument

SHOWN = ("brow_inner", "brow_outer", "frown", "smile", "blink", "jaw", "stretch",
         "head_pitch", "head_yaw", "head_roll", "eye_yaw", "eye_pitch")


class FaceTable(QTableWidget):
    """The face parameters (``SHOWN``) at the cursor, following the document."""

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
        qdoc.cursor.connect(self._refresh)
        qdoc.loaded.connect(self._refresh)
        self._refresh()

    def _refresh(self, *_: object) -> None:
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
