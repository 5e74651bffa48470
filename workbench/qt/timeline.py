"""Waveform, pitch track and tiers on one time axis, with the cursor and the selection; the
tiers are edited in place (``workbench.qt.tieredit``)."""

from __future__ import annotations

import math

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt
from PySide6.QtGui import QColor, QFont
from PySide6.QtWidgets import QScrollBar, QVBoxLayout, QWidget

from ruth_engine.tiers.model import TierSet
from workbench.document import Loaded
from workbench.qt.cursoroverlay import CursorOverlay
from workbench.qt.facefirst import Later, at_once
from workbench.qt.measured import MeasuredRows
from workbench.qt.model import QtDocument
from workbench.qt.pitchrange import PitchTracker
from workbench.qt.spectrogram import SpectrogramRow
from workbench.sampled import PITCH_CEILING_HZ, PITCH_FLOOR_HZ, Sampled
from workbench.qt.tieredit import TierEditor, TierViewBox
from workbench.qt.tierplot import TierRows
from workbench.qt.timeview import TimeViewBox
from workbench.tiers import empty_coding_tiers

AXIS_WIDTH = 78  # px: the same for every plot, so their time axes line up
CURSOR = QColor(220, 30, 30)
SELECTION = QColor(255, 205, 80, 70)
WAVE = QColor(20, 20, 20)
PITCH = QColor(30, 90, 220)
SCROLL_STEPS_PER_S = 1000  # the scrollbar moves in milliseconds

pg.setConfigOptions(foreground="k", antialias=True)


def tier_font() -> QFont:
    font = QFont()
    font.setPointSizeF(7.5)
    return font


class TimelineView(QWidget):
    """Constructed with the document; follows its loaded result, cursor and selection."""

    def __init__(self, qdoc: QtDocument, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.qdoc = qdoc
        self.graphics = pg.GraphicsLayoutWidget()
        self.graphics.setBackground("w")
        self.graphics.ci.layout.setSpacing(0)
        self.wave = self._plot(0, "Sound")
        self.spectrum = self._plot(1, "Hz")
        self.pitch = self._plot(2, "F0 (Hz)")
        self.tiers = self._plot(3, "", TierViewBox())
        for row, stretch in enumerate((3, 3, 2, 6)):
            self.graphics.ci.layout.setRowStretchFactor(row, stretch)
        # measured face tracks under the tiers (File > Import > OpenFace CSV), hidden until then
        self.measured = MeasuredRows(self._plot(4, ""), 4, self.tiers, self.graphics.ci.layout)
        self.spectrogram = SpectrogramRow(self.spectrum, parent=self)
        self.pitch_range = (PITCH_FLOOR_HZ, PITCH_CEILING_HZ)
        self.pitch_tracker = PitchTracker(self)
        self.pitch_tracker.ready.connect(self._show_pitch)
        self.tiers.invertY(True)
        tier_axis = self.tiers.getAxis("left")
        tier_axis.setStyle(tickFont=tier_font(), textFillLimits=[(0, 1.0)])
        self.tiers.showAxis("bottom")
        self.tiers.setLabel("bottom", "time", units="s")
        self._duration = 0.0
        self._shown_sound: tuple[object, int, object] | None = None  # samples, rate, pitch drawn
        self.scrollbar = QScrollBar(Qt.Orientation.Horizontal)
        self.scrollbar.valueChanged.connect(self._scrolled)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(0)
        layout.addWidget(self.graphics, 1)
        layout.addWidget(self.scrollbar)
        self.wave_curve = pg.PlotDataItem(pen=pg.mkPen(WAVE, width=1))
        self.wave_curve.setDownsampling(auto=True, method="peak")
        self.wave_curve.setClipToView(True)
        self.pitch_curve = pg.PlotDataItem(pen=pg.mkPen(PITCH, width=2.5), connect="finite")
        self.wave.addItem(self.wave_curve)
        self.pitch.addItem(self.pitch_curve)
        self.cursors = [self._cursor_line(p) for p in self.plots]
        self.regions = [self._region(p) for p in self.plots]
        # the measured rows' own (not in self.plots: hidden until something is measured)
        self.measured_cursor = self._cursor_line(self.measured.plot)
        self.measured_region = self._region(self.measured.plot)
        self.overlay = CursorOverlay(self.graphics, self._shown_plots, CURSOR)
        self.tier_rows = TierRows(self.tiers)
        self.tier_rows.draw(empty_coding_tiers(qdoc.document.template), None)
        self.editor = TierEditor(qdoc, self.tiers, self.tier_rows, self)
        self.editor.install_keys(self.graphics)
        self.graphics.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.wave.setYRange(-1, 1, padding=0.05)
        self.pitch.setYRange(50, 300, padding=0)
        self.wave.vb.sigXRangeChanged.connect(self._range_changed)
        # the re-layout of a new result: at once, or after the face on its way is painted
        # (the window sets this: workbench.qt.facefirst)
        self.later: Later = at_once
        qdoc.loaded.connect(self._loaded)
        qdoc.tiers.connect(self._tiers_changed)
        qdoc.cursor.connect(self._move_cursor)
        qdoc.selection.connect(self._show_selection)

    @property
    def plots(self) -> list[pg.PlotItem]:
        return [self.wave, self.spectrum, self.pitch, self.tiers]

    def _shown_plots(self) -> list[pg.PlotItem]:
        return [*self.plots, self.measured.plot]

    def set_playing(self, on: bool) -> None:
        """While playing, the cursor is the overlay's (the plots are not drawn again for
        it); when stopped, the plots' own lines, which can be dragged, are back."""
        lines = [*self.cursors, self.measured_cursor]
        if on:
            self.overlay.start(self.qdoc.document.cursor)
            for line in lines:
                line.setVisible(False)
        else:
            self.overlay.stop()
            for line in lines:
                line.setVisible(True)
            self._move_cursor(self.qdoc.document.cursor)

    def show_spectrogram(self, on: bool) -> None:
        """Show or hide the spectrogram row (View menu)."""
        self.spectrum.setVisible(on)
        self.graphics.ci.layout.setRowStretchFactor(1, 3 if on else 0)
        self.graphics.ci.layout.setRowMaximumHeight(1, 1e6 if on else 0)

    # -- building ---------------------------------------------------------------------

    def _plot(self, row: int, label: str, vb: TimeViewBox | None = None) -> pg.PlotItem:
        vb = vb or TimeViewBox()
        plot = self.graphics.addPlot(row=row, col=0, viewBox=vb)
        plot.hideButtons()
        plot.hideAxis("bottom")
        axis = plot.getAxis("left")
        axis.setWidth(AXIS_WIDTH)
        axis.enableAutoSIPrefix(False)
        if label:
            plot.setLabel("left", label)
        vb.clicked.connect(self._clicked)
        vb.dragged.connect(self._dragged)
        if row:
            plot.setXLink(self.wave)
        return plot

    def _cursor_line(self, plot: pg.PlotItem) -> pg.InfiniteLine:
        line = pg.InfiniteLine(0.0, angle=90, movable=True, pen=pg.mkPen(CURSOR, width=1.5),
                               hoverPen=pg.mkPen(CURSOR, width=3))
        line.setZValue(20)
        line.sigPositionChanged.connect(self._cursor_dragged)
        plot.addItem(line, ignoreBounds=True)
        return line

    def _region(self, plot: pg.PlotItem) -> pg.LinearRegionItem:
        region = pg.LinearRegionItem((0, 0), movable=False, brush=pg.mkBrush(SELECTION),
                                     pen=pg.mkPen(None))
        region.setZValue(-10)
        region.setVisible(False)
        plot.addItem(region, ignoreBounds=True)
        return region

    # -- the document's changes -------------------------------------------------------

    def _show(self, loaded: Loaded) -> None:
        duration = loaded.duration
        n = len(loaded.samples)
        shown = self._shown_sound
        # A recording's edits keep its audio and its pitch (the same arrays): not drawn again.
        if shown is None or shown[0] is not loaded.samples or shown[1] != loaded.sample_rate_hz:
            self.wave_curve.setData(np.arange(n, dtype=np.float64) / loaded.sample_rate_hz,
                                    loaded.samples.astype(np.float64))
            peak = float(np.max(np.abs(loaded.samples))) if n else 1.0
            self.wave.setYRange(-peak, peak, padding=0.05)
            self.spectrogram.show(loaded.samples, loaded.sample_rate_hz)
        if shown is None or shown[2] is not loaded.pitch or shown[0] is not loaded.samples:
            if self.pitch_range == (PITCH_FLOOR_HZ, PITCH_CEILING_HZ) and not loaded.pitch_deferred:
                self._show_pitch(loaded.pitch)
            else:  # the document's own range (the loader's track is Praat's default), or none
                self.pitch_tracker.compute(loaded.samples, loaded.sample_rate_hz,
                                           *self.pitch_range)
        self._shown_sound = (loaded.samples, loaded.sample_rate_hz, loaded.pitch)
        old = self._duration
        self._set_duration(duration)
        lo, hi = self.visible_range()
        if abs(duration - old) > 1e-9 and (old <= 0 or (lo <= 1e-6 and hi >= old - 1e-6)):
            self.wave.setXRange(0.0, duration, padding=0)  # all was shown: all is shown again
        self._update_scrollbar()

    def _set_duration(self, duration: float) -> None:
        self._duration = duration
        for plot in [*self.plots, self.measured.plot]:
            plot.vb.setLimits(xMin=0.0, xMax=duration, minXRange=0.01)

    def _loaded(self, loaded: Loaded) -> None:
        # Another duration moves every time on screen: laid out at once (what is clicked
        # next is then where it is shown). The same: after the new face.
        moves = self._shown_sound is None or abs(loaded.duration - self._duration) > 1e-9
        self.later("loaded", lambda: self._show(loaded), not moves)

    def _tiers_changed(self, tiers: object) -> None:
        # Rows added, taken away or moved: drawn at once (as above); else after the face.
        names = tiers.names if isinstance(tiers, TierSet) else None
        self.later("tiers", lambda: self._show_tiers(self.qdoc.document.tiers),
                   names is not None and names == self.tier_rows.names)

    def _show_tiers(self, tiers: object) -> None:
        doc = self.qdoc.document
        shown = tiers if isinstance(tiers, TierSet) else empty_coding_tiers(doc.template)
        self.tier_rows.draw(shown, doc.loaded.schedule if doc.loaded is not None else None)
        self.editor.redraw_marks()

    def set_pitch_range(self, floor: float, ceiling: float) -> None:
        """Praat's pitch settings: the track of the sound shown, from ``floor`` to
        ``ceiling`` Hz (computed again off the GUI thread)."""
        self.pitch_range = (floor, ceiling)
        loaded = self.qdoc.document.loaded
        if loaded is None:
            return
        if self.pitch_range == (PITCH_FLOOR_HZ, PITCH_CEILING_HZ) and not loaded.pitch_deferred:
            self._show_pitch(loaded.pitch)
        else:
            self.pitch_tracker.compute(loaded.samples, loaded.sample_rate_hz, floor, ceiling)

    def _show_pitch(self, pitch: Sampled) -> None:
        f0 = pitch.values
        self.pitch_curve.setData(pitch.times(), f0)
        voiced = f0[np.isfinite(f0)]
        if len(voiced):
            lo, hi = float(np.min(voiced)), float(np.max(voiced))
            self.pitch.setYRange(max(0.0, lo - 20.0), hi + 20.0, padding=0)

    def _move_cursor(self, t: float) -> None:
        if self.overlay.active:  # playing: the lines wait, hidden, until it stops
            self.overlay.move_to(t)
            return
        for line in [*self.cursors, self.measured_cursor]:
            if line.value() != t:
                line.blockSignals(True)
                line.setValue(t)
                line.blockSignals(False)

    def _show_selection(self, span: object) -> None:
        for region in [*self.regions, self.measured_region]:
            if isinstance(span, tuple):
                region.setRegion(span)
                region.setVisible(True)
            else:
                region.setVisible(False)

    # -- the user's gestures ----------------------------------------------------------

    def _clicked(self, t: float) -> None:
        self.qdoc.document.set_selection(None)
        self.qdoc.document.set_cursor(t)

    def _dragged(self, t0: float, t1: float, finished: bool) -> None:
        self.qdoc.document.set_selection((t0, t1))
        if finished:
            self.qdoc.document.set_cursor(min(t0, t1))

    def _cursor_dragged(self, line: pg.InfiniteLine) -> None:
        self.qdoc.document.set_cursor(float(line.value()))

    # -- zoom and scroll --------------------------------------------------------------

    def visible_range(self) -> tuple[float, float]:
        lo, hi = self.wave.vb.viewRange()[0]
        return float(lo), float(hi)

    def zoom(self, factor: float) -> None:
        """Zoom time by ``factor`` (< 1 zooms in) around the cursor when it is in view."""
        lo, hi = self.visible_range()
        t = self.qdoc.document.cursor
        centre = t if lo <= t <= hi else (lo + hi) / 2
        half = (hi - lo) * factor / 2
        self.wave.setXRange(centre - half, centre + half, padding=0)

    def reveal(self, start: float, end: float | None = None) -> None:
        """Scroll (not zoom) so that ``start`` (..``end`` where it fits) is in view."""
        lo, hi = self.visible_range()
        end = start if end is None else end
        if lo <= start and end <= hi:
            return
        width = hi - lo
        left = start if end - start > width or start < lo else end - width
        left = min(max(0.0, left), max(0.0, self._duration - width))
        self.wave.setXRange(left, left + width, padding=0)

    def follow(self, t: float) -> None:
        """During playback: page on when the cursor runs out of a zoomed view, as Praat."""
        lo, hi = self.visible_range()
        if not lo <= t <= hi:
            self.reveal(t)

    def zoom_all(self) -> None:
        self.wave.setXRange(0.0, max(self.qdoc.document.duration, 0.01), padding=0)

    def zoom_selection(self) -> None:
        span = self.qdoc.document.selection
        if span is not None:
            self.wave.setXRange(span[0], span[1], padding=0)

    def _range_changed(self, *_: object) -> None:
        self._update_scrollbar()

    def _update_scrollbar(self) -> None:
        lo, hi = self.visible_range()
        duration = self.qdoc.document.duration
        page = max(1, round((hi - lo) * SCROLL_STEPS_PER_S))
        self.scrollbar.blockSignals(True)
        self.scrollbar.setRange(0, max(0, math.ceil(duration * SCROLL_STEPS_PER_S) - page))
        self.scrollbar.setPageStep(page)
        self.scrollbar.setSingleStep(max(1, page // 10))
        self.scrollbar.setValue(round(lo * SCROLL_STEPS_PER_S))
        self.scrollbar.blockSignals(False)

    def _scrolled(self, value: int) -> None:
        lo, hi = self.visible_range()
        start = value / SCROLL_STEPS_PER_S
        self.wave.setXRange(start, start + (hi - lo), padding=0)
