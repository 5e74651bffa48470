"""Coded against predicted in the window: the switch that drives the face by rule (RUTH's
prediction, the paper's mode) or as coded (copy synthesis from the tiers), and the
comparison view listing each coded action's coded and predicted onset, peak and offset
with their differences in milliseconds (``ruth_engine.schedule.coded.match_actions``)."""

from __future__ import annotations

from PySide6.QtCore import QObject, Qt
from PySide6.QtGui import QAction, QActionGroup, QColor
from PySide6.QtWidgets import (QDockWidget, QMainWindow, QTableWidget, QTableWidgetItem,
                               QToolBar)

from ruth_engine.schedule.coded import Match, animatable, peak_middle
from workbench.qt.facefirst import Later, at_once
from workbench.qt.model import QtDocument

COLUMNS = ("channel", "label", "kind", "coded onset", "coded peak", "coded offset",
           "predicted onset", "predicted peak", "predicted offset", "Δ onset ms", "Δ peak ms",
           "Δ offset ms")
MODES = (("rule", "By rule", "the face as RUTH's rules predict it from the tiers (the "
          "paper's mode)"),
         ("coded", "As coded", "the face as the tiers code it (copy synthesis): underliners "
          "ramp to the coded edges, batons peak at the coded points"))


def row_of(match: Match) -> tuple[str, ...]:
    """The comparison's cells for one coded action (times in s, differences in ms)."""
    c, p = match.coded, match.predicted

    def s(v: float | None) -> str:
        return "" if v is None else f"{v:.3f}"

    def ms(v: float | None) -> str:
        return "" if v is None else f"{v * 1000:+.0f}"
    label = c.label + ("" if animatable(c) else " (not animated)")
    predicted = ("", "", "") if p is None else \
        (s(p.start), f"{p.peak_start:.3f}–{p.peak_end:.3f}", s(p.end))
    if p is None:
        predicted = ("none predicted", "", "")
    return (c.channel, label, c.kind, s(c.start), s(c.peak), s(c.end), *predicted,
            ms(match.onset_delta), ms(match.peak_delta), ms(match.offset_delta))


class Comparison(QObject):
    """The Face menu's switch, its tool bar, and the comparison dock, on ``window``."""

    def __init__(self, window: QMainWindow, qdoc: QtDocument, later: Later = at_once) -> None:
        super().__init__(window)
        self.window, self.qdoc = window, qdoc
        self._later = later
        self.actions: dict[str, QAction] = {}
        self.table = QTableWidget(0, len(COLUMNS))
        self.table.setHorizontalHeaderLabels(list(COLUMNS))
        self.table.setEditTriggers(QTableWidget.EditTrigger.NoEditTriggers)
        self.table.setSelectionBehavior(QTableWidget.SelectionBehavior.SelectRows)
        self.table.verticalHeader().setVisible(False)
        self.table.cellClicked.connect(self._go_to)
        self.dock = QDockWidget("Coded vs predicted", window)
        self.dock.setObjectName("comparisonDock")
        self.dock.setWidget(self.table)
        window.addDockWidget(Qt.DockWidgetArea.BottomDockWidgetArea, self.dock)
        self._switch()
        self.matches: tuple[Match, ...] = ()
        # A table of every coded action is not the edit's face: it is made again after the
        # face is painted (workbench.qt.facefirst), once for the speech and tiers together.
        qdoc.loaded.connect(lambda _l: self._later("comparison", self.refresh, True))
        qdoc.tiers.connect(lambda _t: self._later("comparison", self.refresh, True))
        qdoc.document.animate_changed.connect(self._show_mode)
        self.refresh()

    def _switch(self) -> None:
        menu = self.window.menuBar().addMenu("F&ace")
        self.menu = menu
        bar = QToolBar("Face")
        bar.setObjectName("faceBar")
        bar.setMovable(False)
        group = QActionGroup(bar)
        group.setExclusive(True)
        for mode, text, tip in MODES:
            action = QAction(text, self.window)
            action.setCheckable(True)
            action.setToolTip(f"Drive the face {text.lower()}: {tip}")
            action.triggered.connect(lambda _c=False, m=mode: self.qdoc.document.set_animate(m))
            group.addAction(action)
            bar.addAction(action)
            menu.addAction(action)
            self.actions[mode] = action
        menu.addSeparator()
        view = self.dock.toggleViewAction()
        view.setText("Coded vs predicted")
        menu.addAction(view)
        self.actions["comparison"] = view
        self.window.addToolBar(bar)
        self._show_mode(self.qdoc.document.animate)

    def _show_mode(self, mode: str) -> None:
        self.actions[mode].setChecked(True)

    def refresh(self) -> None:
        matches = self.qdoc.document.comparison()
        if matches == self.matches and self.table.rowCount() == len(matches):
            return  # (the speech again, its actions where they were)
        self.matches = matches
        table = self.table
        table.setRowCount(len(self.matches))
        for r, match in enumerate(self.matches):
            for c, text in enumerate(row_of(match)):
                item = QTableWidgetItem(text)
                if c >= 3:
                    item.setTextAlignment(Qt.AlignmentFlag.AlignRight
                                          | Qt.AlignmentFlag.AlignVCenter)
                if match.predicted is None or not animatable(match.coded):
                    item.setForeground(QColor(150, 60, 60))
                table.setItem(r, c, item)
        table.resizeColumnsToContents()
        self.dock.setWindowTitle(f"Coded vs predicted ({len(self.matches)})")

    def _go_to(self, row: int, _column: int) -> None:
        match = self.matches[row]
        c = match.coded
        t = c.peak if c.peak is not None else c.start
        if t is None and match.predicted is not None:
            t = peak_middle(match.predicted)
        if t is not None:
            self.qdoc.document.set_cursor(t)
