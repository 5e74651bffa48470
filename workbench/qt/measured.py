"""Measured face tracks (OpenFace, through ``ruth_engine.importers.openface``) as rows under
the tiers, on the timeline's time axis: brow raise, frown, smile, blink, head pitch, yaw and
roll. A frame not measured (OpenFace's ``success`` 0, or confidence below the threshold) is a
gap in the curve, shaded, never a 0.

Times: a measured.json holds audio times (``timestamp + offset`` of ``ruth import-openface``).
While footage is open, the rows follow the footage's offset instead (footage time = document
time + offset, docs/workbench.md), so the measurement of a frame lies under the moment that
frame shows; without footage, the file's own times are used.

``MeasuredRows`` draws (one pyqtgraph plot, made by the timeline); ``MeasuredImport`` is File ▸
Import ▸ OpenFace CSV… / Measured tracks (measured.json)… / Remove measured tracks. Opening
another file removes the rows (they measured the previous one's footage).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import pyqtgraph as pg
from PySide6.QtCore import QObject, QRectF
from PySide6.QtGui import QAction, QBrush, QColor, QFont, QPen
from PySide6.QtWidgets import QGraphicsRectItem, QMainWindow, QMenu

from ruth_engine.errors import RuthError
from ruth_engine.importers.openface import Measured, load_measured, read_openface

Array = npt.NDArray[np.float64]

ROWS = (("brow_raise", "brow raise"), ("frown", "frown"), ("smile", "smile"),
        ("blink", "blink"), ("head_pitch", "pitch"), ("head_yaw", "yaw"),
        ("head_roll", "roll"))  # AUs 0..1; the head's angles about their median
HEAD_SPAN_DEG = 10.0  # a head row spans at least +-10 degrees about the track's median
STRETCH = 5  # the rows' share of the timeline's height, beside the tiers' 6
COLOURS = {"brow_raise": QColor(200, 120, 20), "frown": QColor(170, 60, 30),
           "smile": QColor(40, 140, 70), "blink": QColor(90, 90, 90),
           "head_pitch": QColor(60, 80, 200), "head_yaw": QColor(120, 60, 180),
           "head_roll": QColor(30, 140, 170)}
ROW_LINE = QColor(170, 170, 170)
GAP_FILL = QColor(150, 150, 150, 60)
MARGIN = 0.1  # of a row, above and below its curve


def document_times(m: Measured, footage_offset: float | None) -> Array:
    """The frames' times in the document: the file's own, or, with footage open, OpenFace's
    timestamps less the footage's offset (footage time = document time + offset)."""
    if footage_offset is None:
        return m.times
    out: Array = m.times - m.offset - footage_offset
    return out


def row_curve(m: Measured, name: str) -> tuple[Array, str]:
    """A track scaled to 0..1 within its row (NaN gaps kept), and how it is scaled: an AU's
    intensity as is; a head angle about its median, over +-max(10 degrees, its largest
    deviation)."""
    v = m.tracks[name]
    if not name.startswith("head_"):
        return np.clip(v, 0.0, 1.0), "0..1"
    ok = v[~np.isnan(v)]
    if not len(ok):
        return v.copy(), ""
    median = float(np.median(ok))
    span = max(HEAD_SPAN_DEG, float(np.max(np.abs(ok - median))))
    scaled: Array = 0.5 + 0.5 * (v - median) / span
    return scaled, f"±{span:.0f}°"


def gap_runs(times: Array, values: Array) -> list[tuple[float, float]]:
    """The spans of consecutive NaN frames, each from half a frame before its first to half a
    frame after its last."""
    if len(times) < 2:
        return []
    half = float(np.median(np.diff(times))) / 2
    runs: list[tuple[float, float]] = []
    missing = np.isnan(values)
    i = 0
    while i < len(values):
        if missing[i]:
            j = i
            while j + 1 < len(values) and missing[j + 1]:
                j += 1
            runs.append((float(times[i]) - half, float(times[j]) + half))
            i = j + 1
        else:
            i += 1
    return runs


class MeasuredRows:
    """One row per measured track in ``plot`` (row i spans y = i .. i + 1, y down); hidden
    while there is nothing measured. ``curves`` and ``gaps`` hold what is drawn (for tests)."""

    def __init__(self, plot: pg.PlotItem, layout_row: int, tiers: pg.PlotItem,
                 layout: Any) -> None:
        self.plot, self.layout_row, self.tiers, self.layout = plot, layout_row, tiers, layout
        plot.invertY(True)
        plot.setMouseEnabled(x=True, y=False)
        plot.setLabel("bottom", "time", units="s")
        axis = plot.getAxis("left")
        axis.setWidth(tiers.getAxis("left").width())
        font = QFont()
        font.setPointSizeF(7.5)  # as the tiers' names
        axis.setStyle(tickFont=font, textFillLimits=[(0, 1.0)])
        self.curves: dict[str, pg.PlotDataItem] = {}
        self.gaps: dict[str, list[QGraphicsRectItem]] = {}
        self.scales: dict[str, str] = {}
        self._items: list[Any] = []
        self.measured: Measured | None = None
        self._show_row(False)

    def show(self, measured: Measured | None, footage_offset: float | None = None) -> None:
        """Draw ``measured`` (None: hide the rows) at document times (``document_times``)."""
        self.measured = measured
        for item in self._items:
            self.plot.removeItem(item)
        self._items.clear()
        self.curves.clear()
        self.gaps.clear()
        self.scales.clear()
        if measured is None:
            self._show_row(False)
            return
        names = [(k, label) for k, label in ROWS if k in measured.tracks]
        times = document_times(measured, footage_offset)
        ticks = []
        for i, (name, label) in enumerate(names):
            values, scale = row_curve(measured, name)
            self.scales[name] = scale
            ticks.append((i + 0.5, label if scale == "0..1" else f"{label} {scale}".strip()))
            y = i + 1 - MARGIN - (1 - 2 * MARGIN) * values
            curve = pg.PlotDataItem(times, y, pen=pg.mkPen(COLOURS[name], width=1.8),
                                    connect="finite")
            self._add(curve)
            self.curves[name] = curve
            self.gaps[name] = []
            for t0, t1 in gap_runs(times, measured.tracks[name]):
                box = QGraphicsRectItem(QRectF(t0, i, t1 - t0, 1.0))
                box.setBrush(QBrush(GAP_FILL))
                box.setPen(QPen(QColor(0, 0, 0, 0)))
                box.setToolTip("not measured: OpenFace lost the face or was not confident "
                               f"(below {measured.min_confidence:g})")
                self._add(box)
                self.gaps[name].append(box)
        for i in range(len(names) + 1):
            self._add(pg.InfiniteLine(i, angle=0, pen=pg.mkPen(ROW_LINE), movable=False))
        self.plot.getAxis("left").setTicks([ticks, []])
        self.plot.setYRange(0, max(1, len(names)), padding=0)
        self._show_row(True)

    def _add(self, item: Any) -> None:
        self.plot.addItem(item, ignoreBounds=True)
        self._items.append(item)

    def _show_row(self, on: bool) -> None:
        self.plot.setVisible(on)
        self.layout.setRowStretchFactor(self.layout_row, STRETCH if on else 0)
        self.layout.setRowMaximumHeight(self.layout_row, 1e6 if on else 0)
        # the time axis goes under the lowest row shown
        (self.plot if on else self.tiers).showAxis("bottom")
        (self.tiers if on else self.plot).hideAxis("bottom")


MEASURED_FILTER = "Measured tracks (measured.json *.json)"
OPENFACE_FILTER = "OpenFace CSV (*.csv)"


class MeasuredImport(QObject):
    """File ▸ Import ▸ OpenFace CSV… / Measured tracks…: the rows under the tiers, following
    the footage's offset while footage is open."""

    def __init__(self, window: QMainWindow, menu: QMenu,
                 add: Callable[[QMenu, str, str, Callable[[], object]], QAction],
                 ask: Callable[[str, str], Path | None], say: Callable[[str], None]) -> None:
        super().__init__(window)
        from workbench.qt.window import MainWindow

        self.window, self.ask, self.say = window, ask, say
        self.measured: Measured | None = None
        self.rows: MeasuredRows | None = None
        if isinstance(window, MainWindow):
            self.rows = window.timeline.measured
            self.footage = window.footage
            window.footage.opened.connect(lambda _path: self.redraw())
            window.footage_panel.offset.valueChanged.connect(lambda _v: self.redraw())
            window.session.opened.connect(self._document_opened)
        add(menu, "import_openface", "OpenFace CSV…", self.openface_dialog)
        add(menu, "import_measured", "Measured tracks (measured.json)…", self.measured_dialog)
        menu.addSeparator()
        add(menu, "remove_measured", "Remove measured tracks", self.remove)

    def openface_dialog(self) -> None:
        path = self.ask("Import OpenFace measurements (FeatureExtraction CSV)", OPENFACE_FILTER)
        if path is not None:
            self.load(path)

    def measured_dialog(self) -> None:
        path = self.ask("Open measured tracks (ruth import-openface)", MEASURED_FILTER)
        if path is not None:
            self.load(path)

    def load(self, path: Path) -> bool:
        """An OpenFace CSV (by its suffix) or a measured.json; a bad file is said, not raised."""
        try:
            m = read_openface(path) if path.suffix.lower() == ".csv" else load_measured(path)
        except (OSError, RuthError) as exc:
            self.say(f"Cannot import measured tracks from {path}: {exc}")
            return False
        self.measured = m
        self.redraw()
        n = len(m.times)
        gaps = int(np.sum(np.isnan(m.tracks[next(iter(m.tracks))]))) if m.tracks else 0
        self.say(f"Measured tracks from {path.name}: {n} frames, {gaps} not measured")
        return True

    def _document_opened(self, _path: object) -> None:
        """Another file opened: the measurements were of the previous one's footage."""
        if self.measured is not None:
            self.remove()
            self.say("Measured tracks removed: they belonged to the previous file")

    def remove(self) -> None:
        self.measured = None
        self.redraw()

    def footage_offset(self) -> float | None:
        footage = getattr(self, "footage", None)
        return None if footage is None or footage.path is None else float(footage.offset)

    def redraw(self) -> None:
        if self.rows is not None:
            self.rows.show(self.measured, self.footage_offset())
