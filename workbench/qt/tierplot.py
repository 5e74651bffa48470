"""Drawing the read-only tiers (``workbench.tiers``) as rows of one pyqtgraph plot.

Row i spans y = i .. i + 1 with y pointing down; the left axis names the rows.
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtGui import QColor, QFont

from workbench.tiers import Envelope, Interval, Point, Tier, TierKind

INK = QColor(30, 30, 30)
ROW_LINE = QColor(170, 170, 170)
BOUNDARY = QColor(40, 70, 160)
POINT = QColor(170, 40, 40)
ENVELOPE_FILL = {"brow": QColor(230, 160, 40, 110), "smile": QColor(60, 170, 90, 110),
                 "jog": QColor(90, 110, 210, 110), "blink": QColor(140, 140, 140, 110)}
ENVELOPE_EDGE = {k: QColor(c.red(), c.green(), c.blue()) for k, c in ENVELOPE_FILL.items()}


def label_font() -> QFont:
    font = QFont()
    font.setPointSizeF(8.5)
    return font


def draw_tiers(plot: pg.PlotItem, tiers: tuple[Tier, ...], duration: float) -> None:
    """Replace everything in ``plot`` with ``tiers`` (cursor and selection are re-added by
    the caller)."""
    plot.clear()
    plot.getAxis("left").setTicks([[(i + 0.5, t.name) for i, t in enumerate(tiers)], []])
    for i in range(len(tiers) + 1):
        plot.addItem(pg.InfiniteLine(i, angle=0, pen=pg.mkPen(ROW_LINE), movable=False))
    for row, tier in enumerate(tiers):
        if tier.kind is TierKind.INTERVAL:
            _intervals(plot, row, [it for it in tier.items if isinstance(it, Interval)])
        elif tier.kind is TierKind.POINT:
            _points(plot, row, [it for it in tier.items if isinstance(it, Point)])
        else:
            _envelopes(plot, row, tier.name, [it for it in tier.items if isinstance(it, Envelope)])
    plot.setYRange(0, len(tiers), padding=0)


def _text(plot: pg.PlotItem, x: float, y: float, label: str, color: QColor = INK) -> None:
    item = pg.TextItem(label, color=color, anchor=(0.5, 0.5))
    item.setFont(label_font())
    item.setPos(x, y)
    plot.addItem(item)


def _segments(plot: pg.PlotItem, xs: list[float], y0: float, y1: float, color: QColor,
              width: float) -> None:
    if not xs:
        return
    x = np.repeat(np.asarray(xs, np.float64), 2)
    y = np.tile(np.array([y0, y1], np.float64), len(xs))
    plot.addItem(pg.PlotDataItem(x, y, connect="pairs", pen=pg.mkPen(color, width=width)))


def _intervals(plot: pg.PlotItem, row: int, items: list[Interval]) -> None:
    edges = sorted({e for it in items for e in (it.start, it.end)})
    _segments(plot, edges, row, row + 1, BOUNDARY, 1.5)
    for it in items:
        _text(plot, (it.start + it.end) / 2, row + 0.5, it.label)


def _points(plot: pg.PlotItem, row: int, items: list[Point]) -> None:
    _segments(plot, [p.time for p in items], row + 0.62, row + 1, POINT, 2.0)
    for p in items:
        _text(plot, p.time, row + 0.32, p.label, POINT)


def _envelopes(plot: pg.PlotItem, row: int, channel: str, items: list[Envelope]) -> None:
    base = row + 0.94
    for e in items:
        top = base - 0.8 * max(0.15, min(1.0, e.intensity))
        x = [e.start, e.peak_start, e.peak_end, e.end]
        y = [base, top, top, base]
        plot.addItem(pg.PlotDataItem(x, y, pen=pg.mkPen(ENVELOPE_EDGE.get(channel, INK), width=1.5),
                                     fillLevel=base, brush=pg.mkBrush(ENVELOPE_FILL.get(channel, ROW_LINE))))
        _text(plot, (e.peak_start + e.peak_end) / 2, row + 0.45, e.label)
