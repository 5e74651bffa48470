"""Drawing the annotation's tiers as rows of one pyqtgraph plot, with the schedule's actions
behind the rows that made them, the selected item, and every problem outlined in red on
its tier (its message as the tooltip).

Row i spans y = i .. i + 1 with y pointing down; the left axis names the rows. What is
drawn is kept, so that it can be taken away again without touching the cursor and the
selection the timeline adds to the same plot.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QRectF, Qt
from PySide6.QtGui import QBrush, QColor, QFont, QPen
from PySide6.QtWidgets import QGraphicsRectItem

from ruth_engine.schedule.model import Schedule
from ruth_engine.tiers.model import Interval, IntervalTier, Point, TierSet
from workbench.tiers import DERIVED, Envelope, envelopes
from workbench.validation import TierProblem

INK = QColor(30, 30, 30)
DERIVED_INK = QColor(125, 125, 125)
ROW_LINE = QColor(170, 170, 170)
BOUNDARY = QColor(40, 70, 160)
POINT = QColor(170, 40, 40)
PROBLEM = QColor(225, 20, 20)
PROBLEM_FILL = QColor(255, 60, 60, 45)
NOTE = QColor(215, 140, 0)
NOTE_FILL = QColor(255, 190, 40, 40)
FIT = QColor(150, 40, 200)  # a word the recording did not fit (aligned as the coder chose)
FIT_FILL = QColor(170, 60, 230, 50)
CHOSEN = QColor(90, 150, 255, 80)
CURRENT_ROW = QColor(255, 240, 170, 90)
ENVELOPE_FILL = {"brow": QColor(230, 160, 40, 90), "smile": QColor(60, 170, 90, 90),
                 "jog": QColor(90, 110, 210, 90), "blink": QColor(140, 140, 140, 90)}
POINT_HALF_WIDTH_PX = 6  # a point's outline and selection box, either side of it


def label_font() -> QFont:
    font = QFont()
    font.setPointSizeF(8.5)
    return font


def _channel(tier: str) -> str:
    return "blink" if tier == "blinks" else tier.split("_")[0]


class TierRows:
    """The drawn rows of one tier set; ``problem_boxes`` holds (tier, box) for each
    problem shown, for the tests and for the tooltips."""

    def __init__(self, plot: pg.PlotItem) -> None:
        self.plot = plot
        self.names: tuple[str, ...] = ()
        self._lines: list[Any] = []  # the lines between rows (redrawn when the names change)
        # row -> its curves (boundaries, points, envelopes), kept and reused: an item added
        # to or taken from the plot repaints the whole view (pyqtgraph's new item is
        # unbounded at first), new data in a kept item repaints its row
        self._rows: dict[int, list[Any]] = {}
        self._drawn: dict[int, Any] = {}  # row -> what it was drawn from (tier, envelopes)
        self._problems: list[Any] = []
        self._chosen: list[Any] = []
        self._texts: dict[int, list[Any]] = {}  # row -> its pg.TextItems, kept and reused
        self._used = 0
        self._curves_used = 0
        self.problem_boxes: list[tuple[str, QGraphicsRectItem]] = []

    def row_of(self, name: str) -> int | None:
        return self.names.index(name) if name in self.names else None

    # -- the rows -------------------------------------------------------------------------

    def draw(self, tiers: TierSet, schedule: Schedule | None) -> None:
        """Draw ``tiers`` with ``schedule``'s actions behind them. Only the rows whose tier
        or actions changed since the last draw are drawn again (an edit touches one or two:
        a relabel redraws its row, not every row's items)."""
        if tiers.names != self.names:
            self.names = tiers.names
            self._clear(self._lines)
            for row in list(self._rows):
                self._clear_row(row)
            self.plot.getAxis("left").setTicks([[(i + 0.5, n) for i, n in enumerate(self.names)], []])
            for i in range(len(self.names) + 1):
                self._add(self._lines, pg.InfiniteLine(i, angle=0, pen=pg.mkPen(ROW_LINE), movable=False))
        for row, tier in enumerate(tiers.tiers):
            shapes = envelopes(schedule, tier.name) if schedule is not None else ()
            drawn = (tier, shapes)
            if self._drawn.get(row) == drawn:
                continue
            self._drawn[row] = drawn
            self._used = self._curves_used = 0
            for e in shapes:
                self._envelope(row, _channel(tier.name), e)
            ink = DERIVED_INK if tier.name in DERIVED else INK
            if isinstance(tier, IntervalTier):
                self._intervals(row, tier.items, ink)
            else:
                self._points(row, tier.items, ink)
            for item in self._texts.get(row, [])[self._used:]:
                item.setVisible(False)
            for item in self._rows.get(row, [])[self._curves_used:]:
                item.setVisible(False)
        self.plot.setYRange(0, max(1, len(self.names)), padding=0)

    def _clear_row(self, row: int) -> None:
        self._clear(self._rows.setdefault(row, []))
        self._drawn.pop(row, None)
        for item in self._texts.get(row, []):
            item.setVisible(False)

    def _add(self, into: list[Any], item: Any) -> None:
        self.plot.addItem(item, ignoreBounds=True)
        into.append(item)

    def _clear(self, items: list[Any]) -> None:
        for item in items:
            self.plot.removeItem(item)
        items.clear()

    def _text(self, row: int, x: float, y: float, label: str, color: QColor) -> None:
        """A label from the row's pool (making TextItems is most of a redraw's cost)."""
        pool = self._texts.setdefault(row, [])
        if self._used < len(pool):
            item = pool[self._used]
            item.setText(label, color)
            item.setVisible(True)
        else:
            item = pg.TextItem(label, color=color, anchor=(0.5, 0.5))
            item.setFont(label_font())
            self.plot.addItem(item, ignoreBounds=True)
            pool.append(item)
        item.setPos(x, y)
        self._used += 1

    def _curve(self, row: int, x: Any, y: Any, **style: Any) -> None:
        """A curve of the row from its pool (``style``: every option that differs between
        the row's kinds of curve, so that a kept item takes none of its last use's)."""
        pool = self._rows.setdefault(row, [])
        if self._curves_used < len(pool):
            item = pool[self._curves_used]
            item.setData(x, y, **style)
            item.setVisible(True)
        else:
            self._add(pool, pg.PlotDataItem(x, y, **style))
        self._curves_used += 1

    def _segments(self, row: int, xs: list[float], y0: float, y1: float, color: QColor,
                  width: float) -> None:
        if not xs:
            return
        x = np.repeat(np.asarray(xs, np.float64), 2)  # (2 n,)
        y = np.tile(np.array([y0, y1], np.float64), len(xs))  # (2 n,)
        self._curve(row, x, y, connect="pairs", pen=pg.mkPen(color, width=width),
                    fillLevel=None, brush=None)

    def _intervals(self, row: int, items: tuple[Interval, ...], ink: QColor) -> None:
        edges = sorted({e for it in items for e in (it.start, it.end)})
        self._segments(row, edges, row, row + 1, DERIVED_INK if ink == DERIVED_INK else BOUNDARY, 1.5)
        for it in items:
            self._text(row, (it.start + it.end) / 2, row + 0.5, it.label, ink)

    def _points(self, row: int, items: tuple[Point, ...], ink: QColor) -> None:
        color = DERIVED_INK if ink == DERIVED_INK else POINT
        self._segments(row, [p.time for p in items], row + 0.62, row + 1, color, 2.0)
        for p in items:
            self._text(row, p.time, row + 0.32, p.label, color)

    def _envelope(self, row: int, channel: str, e: Envelope) -> None:
        base = row + 0.96
        top = base - 0.85 * max(0.15, min(1.0, e.intensity))
        fill = ENVELOPE_FILL.get(channel, ROW_LINE)
        edge = QColor(fill.red(), fill.green(), fill.blue(), 150)
        self._curve(row, np.array([e.start, e.peak_start, e.peak_end, e.end]),
                    np.array([base, top, top, base]), connect="all",
                    pen=pg.mkPen(edge, width=1), fillLevel=base, brush=pg.mkBrush(fill))

    # -- problems and the chosen item -------------------------------------------------------

    def draw_problems(self, problems: tuple[TierProblem, ...], seconds_per_px: float) -> None:
        self.problem_boxes = []
        used = 0
        for problem in problems:
            row = self.row_of(problem.tier)
            if row is None:
                continue
            note = problem.is_note  # what RUTH does instead of a label: amber, not red
            box = self._pooled(self._problems, used)
            used += 1
            if problem.is_fit:  # a word that did not fit the recording: violet, dashed
                self._box(box, row, problem.start, problem.end, seconds_per_px, FIT, 2.0,
                          FIT_FILL, z=14)
                box.setPen(pg.mkPen(FIT, width=2.0, style=Qt.PenStyle.DashLine))
                box.setToolTip(f"{problem.where()}: the recording does not fit "
                               f"{problem.message} (aligned as you chose: File ▸ Alignment…)")
            else:
                self._box(box, row, problem.start, problem.end, seconds_per_px,
                          NOTE if note else PROBLEM, 1.5 if note else 2.0,
                          NOTE_FILL if note else PROBLEM_FILL, z=14 if note else 15)
                box.setToolTip(f"{problem.where()}: {'note: ' if note else ''}{problem.message}")
            self.problem_boxes.append((problem.tier, box))
        for box in self._problems[used:]:
            box.setVisible(False)

    def draw_chosen(self, row: int | None, span: tuple[float, float] | None,
                    extent: tuple[float, float], seconds_per_px: float) -> None:
        band, box = self._pooled(self._chosen, 0), self._pooled(self._chosen, 1)
        if row is None:
            band.setVisible(False)
            box.setVisible(False)
            return
        band.setRect(QRectF(extent[0], row, extent[1] - extent[0], 1.0))
        band.setPen(QPen(QColor(0, 0, 0, 0)))
        band.setBrush(QBrush(CURRENT_ROW))
        band.setZValue(-20)
        band.setVisible(True)
        if span is not None:
            self._box(box, row, span[0], span[1], seconds_per_px, QColor(40, 100, 230), 1.5,
                      CHOSEN, z=-5)
        else:
            box.setVisible(False)

    def _pooled(self, pool: list[Any], k: int) -> QGraphicsRectItem:
        """Box ``k`` of ``pool``, made and added to the plot when there is none yet (kept
        afterwards, hidden when unused: see ``_rows``)."""
        while len(pool) <= k:
            item = QGraphicsRectItem()
            item.setVisible(False)
            self._add(pool, item)
        box: QGraphicsRectItem = pool[k]
        return box

    def _box(self, box: QGraphicsRectItem, row: int, start: float, end: float,
             seconds_per_px: float, color: QColor, width: float, fill: QColor, z: float) -> None:
        if end - start < 2 * POINT_HALF_WIDTH_PX * seconds_per_px:
            half = POINT_HALF_WIDTH_PX * seconds_per_px
            mid = (start + end) / 2
            start, end = mid - half, mid + half
        box.setRect(QRectF(start, row + 0.06, end - start, 0.88))
        box.setPen(pg.mkPen(color, width=width))
        box.setBrush(QBrush(fill))
        box.setZValue(z)
        box.setToolTip("")
        box.setVisible(True)
