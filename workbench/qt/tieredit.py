"""Editing the tiers with mouse and keyboard, as in Praat and ELAN; every edit goes to the
document as a command (``workbench.edits``), so undo can take it back.

| gesture | effect |
| --- | --- |
| click | chooses the tier and the item under the mouse; an item's span becomes the selection, the cursor at its start (a click on nothing moves the cursor, and says so) |
| double-click an item, F2 | edits its label in place, the tier's vocabulary offered |
| double-click an empty place | adds an item there: a point, or an interval over the word |
| Enter | a boundary (or a point) at the cursor, then its label; at an edge, edits the label or adds (workbench.qt.keys) |
| Delete, Backspace | deletes the chosen item |
| drag a boundary / a point | moves it; intervals sharing the boundary move with it; with Shift, the boundaries at that time on every tier |
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import pyqtgraph as pg
from PySide6.QtCore import QEvent, QObject, QPointF, QRect, Qt, Signal
from PySide6.QtGui import QAction, QColor, QFocusEvent, QKeyEvent, QKeySequence, QStandardItem, \
    QStandardItemModel
from PySide6.QtWidgets import QCompleter, QLineEdit, QWidget

from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier, TierSet
from ruth_engine.tiers.vocabulary import Vocabulary
from workbench.edits import (AddInterval, AddPoint, Delete, Edit, MoveBoundary, MovePoint,
                             Relabel, boundary_limits)
from workbench.qt.model import QtDocument
from workbench.qt.tierplot import TierRows
from workbench.qt.timeview import TimeViewBox
from workbench.tiers import (DERIVED, editable, interval_index_at, item_span, nearest_boundary,
                             nearest_point, span_for_new_interval)

GRAB_PX = 6  # how near a boundary or a point the mouse must be to take it, at least ...
GRAB_S = 0.012  # ... and at least this near in time, however far the view is zoomed in
VALUE_ROLE = Qt.ItemDataRole.UserRole + 1
DRAG_PEN = QColor(230, 30, 30)


class TierViewBox(TimeViewBox):
    """The tiers' view box: the editor gets the mouse first, the time view the rest."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.editor: TierEditor | None = None

    def mouseClickEvent(self, ev: Any) -> None:
        if self.editor is not None and ev.button() == Qt.MouseButton.LeftButton \
                and self.editor.click(ev):
            ev.accept()
            return
        super().mouseClickEvent(ev)

    def mouseDragEvent(self, ev: Any, axis: int | None = None) -> None:
        if self.editor is not None and ev.button() == Qt.MouseButton.LeftButton \
                and axis is None and self.editor.drag(ev):
            ev.accept()
            return
        super().mouseDragEvent(ev, axis)


class LabelEditor(QLineEdit):
    """A label typed in place; a tier's controlled vocabulary offered in a popup (each value
    with what it means). Enter or a click in the popup keeps it, Esc leaves it."""

    committed = Signal(str)
    cancelled = Signal()

    def __init__(self, parent: QWidget) -> None:
        super().__init__(parent)
        self.hide()
        self.setObjectName("label-editor")
        self.model = QStandardItemModel(self)
        self.completer_ = QCompleter(self.model, self)
        self.completer_.setCompletionRole(VALUE_ROLE)
        self.completer_.setCompletionMode(QCompleter.CompletionMode.UnfilteredPopupCompletion)
        self.completer_.setCaseSensitivity(Qt.CaseSensitivity.CaseSensitive)
        self.completer_.setWidget(self)
        self.completer_.activated.connect(self._chosen)
        self.returnPressed.connect(self._commit)
        self._on_commit: Callable[[str], None] | None = None

    def open(self, rect: QRect, text: str, vocabulary: Vocabulary | None,
             on_commit: Callable[[str], None]) -> None:
        self._on_commit = on_commit
        self.model.clear()
        for value, meaning in vocabulary.entries if vocabulary else ():
            item = QStandardItem(f"{value}    {meaning}")
            item.setData(value, VALUE_ROLE)
            self.model.appendRow(item)
        self.setGeometry(rect)
        self.setText(text)
        self.selectAll()
        self.show()
        self.raise_()
        self.setFocus(Qt.FocusReason.OtherFocusReason)
        if self.model.rowCount():
            self.completer_.complete()

    @property
    def popup_values(self) -> list[str]:
        return [str(self.model.item(r).data(VALUE_ROLE)) for r in range(self.model.rowCount())]

    def _chosen(self, value: str) -> None:
        self.setText(value)
        self._commit()

    def _commit(self) -> None:
        callback, self._on_commit = self._on_commit, None
        text = self.text()
        self._close()
        if callback is not None:
            callback(text)
            self.committed.emit(text)

    def cancel(self) -> None:
        was_open = self.isVisible()
        self._on_commit = None
        self._close()
        if was_open:
            self.cancelled.emit()

    def _close(self) -> None:
        popup = self.completer_.popup()
        if popup is not None and popup.isVisible():
            popup.hide()
        self.hide()

    def event(self, ev: QEvent) -> bool:
        if ev.type() == QEvent.Type.ShortcutOverride and isinstance(ev, QKeyEvent) and \
                ev.key() in (Qt.Key.Key_Escape, Qt.Key.Key_Return, Qt.Key.Key_Enter,
                             Qt.Key.Key_Space, Qt.Key.Key_Delete, Qt.Key.Key_Backspace):
            ev.accept()  # typed here, not the window's shortcuts (Esc stops, Space plays)
            return True
        return super().event(ev)

    def keyPressEvent(self, ev: QKeyEvent) -> None:
        if ev.key() == Qt.Key.Key_Escape:
            self.cancel()
            return
        super().keyPressEvent(ev)

    def focusOutEvent(self, ev: QFocusEvent) -> None:
        super().focusOutEvent(ev)
        if ev.reason() != Qt.FocusReason.PopupFocusReason and self.isVisible():
            self._commit()  # as in Praat and ELAN: clicking elsewhere keeps what was typed


@dataclass
class _Drag:
    tiers: tuple[str, ...]  # the interval tiers whose boundary moves, or the point's tier
    time: float
    lo: float
    hi: float
    index: int | None  # the point's index; None for a boundary
    line: Any  # the preview


class TierEditor(QObject):
    """The gestures on the tier rows, turned into the document's edits."""

    chosen_changed = Signal()

    def __init__(self, qdoc: QtDocument, plot: pg.PlotItem, rows: TierRows,
                 host: QWidget) -> None:
        super().__init__(host)
        self.qdoc = qdoc
        self.plot = plot
        self.rows = rows
        self.host = host
        self.tier: str | None = None  # the chosen tier
        self.index: int | None = None  # the chosen item on it
        self.label_editor = LabelEditor(host)
        self._drag: _Drag | None = None
        self.actions: list[QAction] = []
        self._keys_widget: QWidget | None = None
        self.label_editor.committed.connect(self._focus_keys)
        self.label_editor.cancelled.connect(self._focus_keys)
        vb = plot.vb
        assert isinstance(vb, TierViewBox)
        vb.editor = self
        qdoc.tiers.connect(self._tiers_changed)
        vb.sigXRangeChanged.connect(lambda *_: self.redraw_marks())

    # -- where things are --------------------------------------------------------------

    @property
    def tiers(self) -> TierSet | None:
        return self.qdoc.document.tiers

    def seconds_per_px(self) -> float:
        return float(self.plot.vb.viewPixelSize()[0]) or 1e-3

    def grab_tolerance(self) -> float:
        """Seconds: GRAB_PX on screen, and never less than GRAB_S."""
        return max(GRAB_PX * self.seconds_per_px(), GRAB_S)

    def _locate(self, scene_pos: QPointF) -> tuple[str | None, float]:
        p = self.plot.vb.mapSceneToView(scene_pos)
        row = int(p.y()) if p.y() >= 0 else -1
        names = self.rows.names
        return (names[row] if 0 <= row < len(names) else None), float(p.x())

    def _item_at(self, name: str, t: float) -> int | None:
        tiers = self.tiers
        tier = tiers.get(name) if tiers is not None else None
        if isinstance(tier, PointTier):
            return nearest_point(tier, t, self.grab_tolerance())
        if isinstance(tier, IntervalTier):
            return interval_index_at(tier, t)
        return None

    def choose(self, tier: str | None, index: int | None) -> None:
        self.tier, self.index = tier, index
        self.redraw_marks()
        self.chosen_changed.emit()

    def chosen_item(self) -> Any:
        tiers = self.tiers
        tier = tiers.get(self.tier) if tiers is not None and self.tier else None
        if tier is None or self.index is None or not 0 <= self.index < len(tier.items):
            return None
        return tier.items[self.index]

    def redraw_marks(self) -> None:
        tiers = self.tiers
        row = self.rows.row_of(self.tier) if self.tier else None
        item = self.chosen_item()
        extent = (tiers.xmin, tiers.xmax) if tiers is not None else (0.0, 1.0)
        self.rows.draw_chosen(row, item_span(item) if item is not None else None, extent,
                              self.seconds_per_px())
        self.rows.draw_problems(self.qdoc.document.problems, self.seconds_per_px())

    def _tiers_changed(self, tiers: object) -> None:
        if not isinstance(tiers, TierSet) or (self.tier and tiers.get(self.tier) is None):
            self.tier = self.index = None
        elif self.chosen_item() is None:
            self.index = None
        self.redraw_marks()

    # -- the mouse -----------------------------------------------------------------------

    def click(self, ev: Any) -> bool:
        """Choose what was clicked; a double click edits or adds. True when handled fully
        (a single click also moves the cursor: False)."""
        self.label_editor.cancel()
        self._focus_keys()
        name, t = self._locate(ev.scenePos())
        if name is None:
            return False
        index = self._item_at(name, t)
        self.choose(name, index)
        if not ev.double():
            return self._select_clicked(name, index, t)
        if index is not None:
            self.edit_label()
        else:
            self.add_at(name, t, None)
        return True

    def _select_clicked(self, name: str, index: int | None, t: float) -> bool:
        """As in Praat: a click in an interval selects its span (the cursor at its start);
        a click that chooses nothing says so. True when the click was taken here."""
        item = self.chosen_item()
        doc = self.qdoc.document
        if item is None:
            doc.status_changed.emit(f"Nothing on {name} at {t:.3f} s: double-click or press "
                                    "Enter to add there")
            return False
        start, end = item_span(item)
        doc.set_selection((start, end) if end > start else None)
        doc.set_cursor(start)
        return True

    def drag(self, ev: Any) -> bool:
        if ev.isStart():
            self._drag = self._start_drag(ev)
        drag = self._drag
        if drag is None:
            return False
        t = min(max(float(self.plot.vb.mapSceneToView(ev.scenePos()).x()), drag.lo), drag.hi)
        drag.line.setValue(t)
        if ev.isFinish():
            self.plot.removeItem(drag.line)
            self._drag = None
            if abs(t - drag.time) > 1e-6:
                edit: Edit = (MovePoint(drag.tiers[0], drag.index, t) if drag.index is not None
                              else MoveBoundary(drag.tiers, drag.time, t))
                self.qdoc.document.edit(edit)
        return True

    def _start_drag(self, ev: Any) -> _Drag | None:
        tiers = self.tiers
        name, t = self._locate(ev.buttonDownScenePos())
        if tiers is None or name is None or not editable(tiers, name):
            return None
        tier = tiers.get(name)
        tolerance = self.grab_tolerance()
        margin = 1e-3
        if isinstance(tier, PointTier):
            index = nearest_point(tier, t, tolerance)
            if index is None:
                return None
            self.choose(name, index)
            return _Drag((name,), tier.items[index].time, tiers.xmin, tiers.xmax, index,
                         self._preview(tier.items[index].time))
        assert isinstance(tier, IntervalTier)
        edge = nearest_boundary(tier, t, tolerance)
        if edge is None:
            return None
        shift = bool(ev.modifiers() & Qt.KeyboardModifier.ShiftModifier)
        names = self._sharing(tiers, edge) if shift else (name,)
        limits = [boundary_limits(tiers.interval_tier(n) or tier, edge, tiers.xmin, tiers.xmax)
                  for n in names]
        lo, hi = max(a for a, _ in limits) + margin, min(b for _, b in limits) - margin
        return _Drag(names, edge, lo, hi, None, self._preview(edge))

    def _sharing(self, tiers: TierSet, edge: float) -> tuple[str, ...]:
        return tuple(t.name for t in tiers.tiers if isinstance(t, IntervalTier)
                     and editable(tiers, t.name)
                     and nearest_boundary(t, edge, 1e-9) is not None)

    def _preview(self, t: float) -> Any:
        line = pg.InfiniteLine(t, angle=90, pen=pg.mkPen(DRAG_PEN, width=2, style=Qt.PenStyle.DashLine))
        line.setZValue(30)
        self.plot.addItem(line, ignoreBounds=True)
        return line

    # -- the keys ------------------------------------------------------------------------

    def install_keys(self, widget: QWidget) -> None:
        """Delete while ``widget`` (the timeline) has the focus; Enter, F2, the arrows and
        the label hotkeys are the window's (``workbench.qt.keys``)."""
        self._keys_widget = widget
        for keys, slot in (((QKeySequence(QKeySequence.StandardKey.Delete),
                             QKeySequence(Qt.Key.Key_Backspace)), self.delete),):
            action = QAction(widget)
            action.setShortcuts(list(keys))
            action.setShortcutContext(Qt.ShortcutContext.WidgetWithChildrenShortcut)
            action.triggered.connect(slot)
            widget.addAction(action)
            self.actions.append(action)

    def _focus_keys(self, *_: object) -> None:
        if self._keys_widget is not None and not self.label_editor.isVisible():
            self._keys_widget.setFocus(Qt.FocusReason.MouseFocusReason)

    def enter(self) -> None:
        """Edit the chosen item's label, or add one at the cursor on the chosen tier."""
        if self.chosen_item() is not None:
            self.edit_label()
        elif self.tier is not None:
            doc = self.qdoc.document
            self.add_at(self.tier, doc.cursor, doc.selection)

    def delete(self) -> None:
        if self.chosen_item() is None or self.tier is None or self.index is None:
            return
        if self._refuse_derived(self.tier):
            return
        if self.qdoc.document.edit(Delete(self.tier, self.index)):
            self.choose(self.tier, None)

    # -- adding and labelling --------------------------------------------------------------

    def editable(self, name: str) -> bool:
        """Whether ``name`` takes edits (derived tiers say why not, in the status bar)."""
        return not self._refuse_derived(name)

    def apply(self, edit: Edit) -> bool:
        """The document makes ``edit``; the item it made or changed stays chosen."""
        if not self.qdoc.document.edit(edit):
            return False
        if isinstance(edit, Relabel):
            self.redraw_marks()
        elif isinstance(edit, (AddInterval, AddPoint)):
            span = ((edit.start, edit.end) if isinstance(edit, AddInterval)
                    else (edit.time, edit.time))
            self._choose_after(edit.tier, span[0], span[1], False)
        return True

    def _refuse_derived(self, name: str) -> bool:
        if name in DERIVED:
            self.qdoc.document.status_changed.emit(
                f"{name} follow from the {'speech' if name == 'phones' else 'tones'}: "
                "they are not edited")
            return True
        return False

    def add_at(self, name: str, t: float, selection: tuple[float, float] | None) -> None:
        tiers = self.tiers
        if tiers is None or self._refuse_derived(name):
            return
        tier = tiers.get(name)
        if isinstance(tier, PointTier):
            self._ask_label(name, t, t, "", lambda label: AddPoint(name, t, label))
            return
        span = span_for_new_interval(tiers, name, t, selection)
        if span is None:
            self.qdoc.document.status_changed.emit(f"No room on {name} at {t:.3f} s")
            return
        self._ask_label(name, span[0], span[1], "",
                        lambda label: AddInterval(name, span[0], span[1], label))

    def edit_label(self) -> None:
        item, name, index = self.chosen_item(), self.tier, self.index
        if item is None or name is None or index is None or self._refuse_derived(name):
            return
        start, end = item_span(item)
        self._ask_label(name, start, end, item.label, lambda label: Relabel(name, index, label))

    def ask_label(self, name: str, start: float, end: float, text: str,
                  make: Callable[[str], Edit]) -> None:
        """The label editor over ``start``..``end`` of tier ``name``; ``make`` turns the
        label typed into the edit."""
        self._ask_label(name, start, end, text, make)

    def _ask_label(self, name: str, start: float, end: float, text: str,
                   make: Callable[[str], Edit]) -> None:
        def commit(label: str) -> None:
            if label.strip() and label.strip() != text:
                edit = make(label)
                if self.qdoc.document.edit(edit):
                    self._choose_after(name, start, end, isinstance(edit, Relabel))
        vocabulary = self.qdoc.document.template.vocabularies().get(name)
        self.label_editor.open(self._rect(name, start, end), text, vocabulary, commit)

    def _choose_after(self, name: str, start: float, end: float, same_index: bool) -> None:
        tiers = self.tiers
        tier = tiers.get(name) if tiers is not None else None
        if tier is None or same_index:
            self.redraw_marks()
            return
        items: tuple[Interval | Point, ...] = tier.items
        index = next((k for k, it in enumerate(items) if item_span(it) == (start, end)), None)
        self.choose(name, index)

    def _rect(self, name: str, start: float, end: float) -> QRect:
        """Where the label editor goes: over the item, in the host's coordinates."""
        row = self.rows.row_of(name) or 0
        vb = self.plot.vb
        top_left = vb.mapViewToScene(QPointF(start, row + 0.1))
        bottom_right = vb.mapViewToScene(QPointF(end, row + 0.9))
        view = vb.scene().views()[0]
        a = view.mapTo(self.host, view.mapFromScene(top_left))
        b = view.mapTo(self.host, view.mapFromScene(bottom_right))
        width = max(90, b.x() - a.x())
        x = (a.x() + b.x()) // 2 - width // 2
        return QRect(max(0, x), a.y(), width, max(22, b.y() - a.y()))
