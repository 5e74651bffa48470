"""The playback cursor as a cheap overlay over the timeline's plots.

While playing, the plots are drawn once into a picture (again only when their scene
changes: new data, a new range, the page turning), and an opaque widget over them shows
that picture with the cursor line on top. Each tick repaints two strips a few pixels wide
(where the line was and where it is), copied from the picture: no plot curve is drawn
again for a moving cursor. When playback stops the overlay goes and the plots' own cursor
lines (which can be dragged) are back.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import pyqtgraph as pg
from PySide6.QtCore import QEvent, QObject, QPointF, QRect, QRectF, Qt, QTimer
from PySide6.QtGui import QColor, QPainter, QPaintEvent, QPen, QPixmap
from PySide6.QtWidgets import QWidget

STRIP_PX = 3  # either side of the line: what one tick repaints


@dataclass(frozen=True)
class Lane:
    """Where one plot's time axis lies in the overlay: x = scale * t + offset, inside the
    plot's box (pixels)."""

    scale: float
    offset: float
    left: int
    right: int
    top: int
    bottom: int

    def x(self, t: float) -> int:
        return round(self.scale * t + self.offset)


class CursorOverlay(QWidget):
    def __init__(self, view: pg.GraphicsView, plots: Callable[[], list[pg.PlotItem]],
                 colour: QColor, width: float = 1.5) -> None:
        super().__init__(view.viewport())
        self.view = view
        self.plots = plots
        self.pen = QPen(colour, width)
        self.snapshots = 0  # how many times the plots were drawn into the picture
        self._picture: QPixmap | None = None
        self._lanes: list[Lane] = []
        self._t = 0.0
        self._x: int | None = None
        self._active = False
        self._retake = QTimer(self)
        self._retake.setSingleShot(True)
        self._retake.setInterval(0)
        self._retake.timeout.connect(self._take)
        self.setAttribute(Qt.WidgetAttribute.WA_TransparentForMouseEvents)
        self.setAttribute(Qt.WidgetAttribute.WA_OpaquePaintEvent)
        self.setAttribute(Qt.WidgetAttribute.WA_NoSystemBackground)
        self.hide()
        view.scene().changed.connect(self._scene_changed)
        view.viewport().installEventFilter(self)

    @property
    def active(self) -> bool:
        return self._active

    def start(self, t: float) -> None:
        self._t = t
        self._active = True
        self.setGeometry(self.view.viewport().rect())
        self._take()
        self.show()
        self.raise_()

    def stop(self) -> None:
        self._active = False
        self._retake.stop()
        self.hide()
        self._picture = None

    def move_to(self, t: float) -> None:
        self._t = t
        x = self._lanes[0].x(t) if self._lanes else None
        if x == self._x:
            return
        for old in (self._x, x):
            if old is not None:
                self.update(QRect(old - STRIP_PX, 0, 2 * STRIP_PX + 1, self.height()))
        self._x = x

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        if event.type() == QEvent.Type.Resize and self.isVisible():
            self.setGeometry(self.view.viewport().rect())
            self._retake.start()
        return False

    def _scene_changed(self, _regions: object) -> None:
        if self.isVisible():
            self._retake.start()  # once, however many changes came at a time

    def _take(self) -> None:
        """Draw the plots (the scene, without this overlay) into the picture."""
        ratio = self.devicePixelRatioF()
        picture = QPixmap(round(self.width() * ratio), round(self.height() * ratio))
        picture.setDevicePixelRatio(ratio)
        picture.fill(Qt.GlobalColor.white)
        painter = QPainter(picture)
        self.view.render(painter, QRectF(self.rect()), self.view.viewport().rect())
        painter.end()
        self._picture = picture
        self._lanes = [self._lane(p) for p in self.plots() if p.isVisible()]
        self._x = self._lanes[0].x(self._t) if self._lanes else None
        self.snapshots += 1
        self.update()

    def _lane(self, plot: pg.PlotItem) -> Lane:
        vb = plot.vb
        rect = self.view.mapFromScene(vb.sceneBoundingRect()).boundingRect()
        x0 = self.view.mapFromScene(vb.mapViewToScene(QPointF(0.0, 0.0))).x()
        x1 = self.view.mapFromScene(vb.mapViewToScene(QPointF(1.0, 0.0))).x()
        return Lane(float(x1 - x0), float(x0), rect.left(), rect.right(), rect.top(), rect.bottom())

    def paintEvent(self, event: QPaintEvent) -> None:
        painter = QPainter(self)
        area = event.rect()
        if self._picture is not None:
            painter.drawPixmap(area, self._picture, _scaled(area, self.devicePixelRatioF()))
        else:
            painter.fillRect(area, Qt.GlobalColor.white)
        painter.setPen(self.pen)
        for lane in self._lanes:
            x = lane.x(self._t)
            if lane.left <= x <= lane.right:
                painter.drawLine(QPointF(x, lane.top), QPointF(x, lane.bottom))


def _scaled(rect: QRect, ratio: float) -> QRect:
    return QRect(round(rect.x() * ratio), round(rect.y() * ratio),
                 round(rect.width() * ratio), round(rect.height() * ratio))
