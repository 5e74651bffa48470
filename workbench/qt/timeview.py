"""A pyqtgraph ViewBox for time: click sets the cursor, left-drag selects, the wheel zooms
time only, middle-drag pans (as in Praat's sound editor)."""

from __future__ import annotations

from typing import Any

import pyqtgraph as pg
from PySide6.QtCore import Qt, Signal


class TimeViewBox(pg.ViewBox):  # type: ignore[misc]
    clicked = Signal(float)  # seconds
    dragged = Signal(float, float, bool)  # from, to (seconds), finished

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(enableMenu=False, **kwargs)
        self.setMouseEnabled(x=True, y=False)

    def mouseClickEvent(self, ev: Any) -> None:
        if ev.button() == Qt.MouseButton.LeftButton:
            ev.accept()
            self.clicked.emit(float(self.mapSceneToView(ev.scenePos()).x()))
        else:
            super().mouseClickEvent(ev)

    def mouseDragEvent(self, ev: Any, axis: int | None = None) -> None:
        if ev.button() == Qt.MouseButton.LeftButton and axis is None:
            ev.accept()
            t0 = float(self.mapSceneToView(ev.buttonDownScenePos()).x())
            t1 = float(self.mapSceneToView(ev.scenePos()).x())
            self.dragged.emit(t0, t1, bool(ev.isFinish()))
        else:
            super().mouseDragEvent(ev, axis)
