"""Praat's and ELAN's keys in the workbench, and the cheat sheet that lists them.

One table, :data:`KEYS`, names every binding: the window's actions are made from it, the
Help menu's cheat sheet shows it, docs/workbench.md repeats it (a test keeps them equal).
Praat's Sound and TextGrid editors lend Tab (play or stop), Shift+Tab (play the window),
Enter (a boundary or a point at the cursor), the arrows and the zoom keys Ctrl+N/I/O/A/B;
ELAN lends Ctrl+Space (play/pause), label hotkeys from the tier's controlled vocabulary and
double-click to edit. Open and Import move to Ctrl+Shift+O and Ctrl+Shift+I, as Praat's zoom
keys take Ctrl+O and Ctrl+I.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from PySide6.QtCore import QObject, Qt
from PySide6.QtGui import QAction, QGuiApplication, QKeySequence
from PySide6.QtWidgets import QInputDialog, QWidget

from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier
from workbench.edits import AddInterval, AddPoint, Edit, Relabel, SplitInterval
from workbench.qt.playback import Playback
from workbench.qt.tieredit import TierEditor
from workbench.qt.timeline import TimelineView
from workbench.tiers import item_span, span_for_new_interval

BOUNDARY_MARGIN_S = 1e-3  # Enter this near an interval's edge edits its label instead
CLIPBOARD_TAG = "ruth-annotation"


@dataclass(frozen=True)
class Binding:
    name: str
    keys: tuple[str, ...]  # QKeySequence strings, the first one shown
    text: str  # the action's text in menus
    what: str  # the cheat sheet's line
    menu: str  # Edit | View | Play | Tier (where the action is listed)
    timeline_only: bool = False  # only while the timeline has the focus (arrows, digits)


LABEL_HOTKEYS = 9
KEYS: tuple[Binding, ...] = (
    Binding("play_stop", ("Tab",), "Play or stop", "play the selection (else from the cursor "
            "to the window's end), or stop (Praat)", "Play"),
    Binding("play_window", ("Shift+Tab", "Shift+Backtab"), "Play window",
            "play what the window shows (Praat)", "Play"),
    Binding("play_pause", ("Ctrl+Space",), "Play/pause", "play from the cursor or pause "
            "(ELAN)", "Play"),
    Binding("zoom_selection", ("Ctrl+N",), "Zoom to selection", "zoom to the selection "
            "(Praat)", "View"),
    Binding("zoom_in", ("Ctrl+I", "Ctrl+="), "Zoom in", "zoom in (Praat)", "View"),
    Binding("zoom_out", ("Ctrl+O", "Ctrl+-"), "Zoom out", "zoom out (Praat)", "View"),
    Binding("zoom_all", ("Ctrl+A",), "Show all", "show the whole sound (Praat)", "View"),
    Binding("zoom_back", ("Ctrl+B",), "Zoom back", "back to the previous zoom (Praat)",
            "View"),
    Binding("boundary", ("Return", "Enter"), "Add boundary or point at cursor",
            "a boundary (interval tier) or a point (point tier) at the cursor on the chosen "
            "tier, then type its label; at an edge, edit the chosen label (Praat)", "Edit",
            timeline_only=True),
    Binding("edit_label", ("F2",), "Edit label", "edit the chosen label (also double-click, "
            "as in ELAN)", "Edit", timeline_only=True),
    Binding("previous_item", ("Left",), "Previous interval or point",
            "choose and select the previous interval or point on the chosen tier", "Edit",
            timeline_only=True),
    Binding("next_item", ("Right",), "Next interval or point",
            "choose and select the next interval or point on the chosen tier", "Edit",
            timeline_only=True),
    Binding("tier_up", ("Up",), "Tier above", "choose the tier above", "Edit",
            timeline_only=True),
    Binding("tier_down", ("Down",), "Tier below", "choose the tier below", "Edit",
            timeline_only=True),
    Binding("copy", ("Ctrl+C",), "Copy annotation", "copy the chosen annotation", "Edit"),
    Binding("cut", ("Ctrl+X",), "Cut annotation", "copy and delete the chosen annotation",
            "Edit"),
    Binding("paste", ("Ctrl+V",), "Paste annotation", "paste onto the chosen tier at the "
            "cursor (an interval keeps its length)", "Edit"),
    Binding("find", ("Ctrl+F",), "Find label…", "find a label on any tier", "Edit"),
    Binding("find_next", ("F3",), "Find next", "find the label again, further on", "Edit"),
) + tuple(
    Binding(f"label_{k}", (str(k),), f"Label {k}", "", "Edit", timeline_only=True)
    for k in range(1, LABEL_HOTKEYS + 1))
# Shown in the cheat sheet as one line for the nine label hotkeys and for keys of others.
OTHER_KEYS: tuple[tuple[str, str], ...] = (
    ("1 … 9", "label the chosen item (or add at the cursor) with the tier's vocabulary entry "
              "1 … 9, in the order the template lists them (ELAN's CV hotkeys)"),
    ("Space", "play from the cursor / stop"),
    ("Shift+Space", "play the selection (all when none)"),
    ("Esc", "stop"),
    ("Delete, Backspace", "delete the chosen item"),
    ("double-click", "edit the label (an item) or add one (an empty place)"),
    ("click an interval", "choose it and select its span"),
    ("drag a boundary or point", "move it (Shift: the boundaries at that time on every tier)"),
    ("Ctrl+Z, Ctrl+Shift+Z", "undo, redo"),
    ("Ctrl+Shift+O, Ctrl+Shift+I", "open, import annotations"),
    ("Ctrl+S, Ctrl+Shift+S, Ctrl+E, Ctrl+Q", "save, save as, export video, quit"),
)


def cheat_sheet() -> list[tuple[str, str]]:
    """(keys, what they do), as Help ▸ Keyboard shortcuts and docs/workbench.md show them."""
    rows = [(", ".join(b.keys[:1] if b.name == "play_window" else b.keys), b.what)
            for b in KEYS if b.what]
    return rows + list(OTHER_KEYS)


class EditorKeys(QObject):
    """The bindings of :data:`KEYS` on ``window``'s actions (``actions_by_name``)."""

    def __init__(self, window: QWidget, timeline: TimelineView, playback: Playback,
                 status: Callable[[str], None]) -> None:
        super().__init__(window)
        self.window, self.timeline, self.playback = window, timeline, playback
        self.editor: TierEditor = timeline.editor
        self.qdoc = timeline.qdoc
        self.status = status
        self.zooms: list[tuple[float, float]] = []  # for Ctrl+B
        self.found: tuple[str, str, int] | None = None  # text, tier, index of the last find
        self.actions: dict[str, QAction] = {}
        slots: dict[str, Callable[[], None]] = {
            "play_stop": self.play_or_stop, "play_window": self.play_window,
            "play_pause": playback.toggle, "zoom_selection": self._zooming(timeline.zoom_selection),
            "zoom_in": self._zooming(lambda: timeline.zoom(0.5)),
            "zoom_out": self._zooming(lambda: timeline.zoom(2.0)),
            "zoom_all": self._zooming(timeline.zoom_all), "zoom_back": self.zoom_back,
            "boundary": self.boundary, "edit_label": self.editor.edit_label,
            "previous_item": lambda: self.step(-1), "next_item": lambda: self.step(+1),
            "tier_up": lambda: self.step_tier(-1), "tier_down": lambda: self.step_tier(+1),
            "copy": lambda: None if self.copy() else None, "cut": self.cut, "paste": self.paste, "find": self.find,
            "find_next": self.find_next,
        }
        for k in range(1, LABEL_HOTKEYS + 1):
            slots[f"label_{k}"] = lambda k=k: self.label_hotkey(k)  # type: ignore[misc]
        for binding in KEYS:
            self.actions[binding.name] = self._action(binding, slots[binding.name])

    def _action(self, binding: Binding, slot: Callable[[], None]) -> QAction:
        host = self.timeline.graphics if binding.timeline_only else self.window
        action = QAction(binding.text, host)
        action.setShortcuts([QKeySequence(k) for k in binding.keys])
        action.setShortcutContext(Qt.ShortcutContext.WidgetWithChildrenShortcut
                                  if binding.timeline_only else Qt.ShortcutContext.WindowShortcut)
        action.triggered.connect(lambda _checked=False: slot())
        host.addAction(action)
        return action

    # -- playing ------------------------------------------------------------------------

    def play_or_stop(self) -> None:
        """Praat's Tab: stop when playing; else the selection, or from the cursor to the
        end of what the window shows."""
        if self.playback.playing:
            self.playback.stop()
            return
        doc = self.qdoc.document
        if doc.selection is not None:
            self.playback.play_span(*doc.selection)
            return
        lo, hi = self.timeline.visible_range()
        start = doc.cursor if lo <= doc.cursor < hi - 1e-3 else lo
        self.playback.play_span(start, min(hi, doc.duration))

    def play_window(self) -> None:
        lo, hi = self.timeline.visible_range()
        self.playback.play_span(max(0.0, lo), min(hi, self.qdoc.document.duration))

    # -- zoom ---------------------------------------------------------------------------

    def _zooming(self, zoom: Callable[[], None]) -> Callable[[], None]:
        def zoomed() -> None:
            before = self.timeline.visible_range()
            zoom()
            if self.timeline.visible_range() != before:
                self.zooms.append(before)
                del self.zooms[:-50]
        return zoomed

    def zoom_back(self) -> None:
        if not self.zooms:
            self.status("No earlier zoom to go back to")
            return
        lo, hi = self.zooms.pop()
        self.timeline.wave.setXRange(lo, hi, padding=0)

    # -- choosing -----------------------------------------------------------------------

    def _tier(self) -> IntervalTier | PointTier | None:
        tiers, name = self.editor.tiers, self.editor.tier
        if tiers is None or name is None:
            self.status("Choose a tier first: click it")
            return None
        return tiers.get(name)

    def step(self, direction: int) -> None:
        """Choose the previous or next item on the chosen tier; select its span, the cursor
        at its start."""
        tier = self._tier()
        if tier is None or not tier.items:
            return
        t = self.qdoc.document.cursor
        if self.editor.index is not None:
            index = self.editor.index + direction
        else:  # from the cursor: the first item after it, or the last before it
            starts = [item_span(item)[0] for item in tier.items]
            after = [k for k, s in enumerate(starts) if s > t + 1e-9]
            before = [k for k, s in enumerate(starts) if s < t - 1e-9]
            index = (after[0] if after else len(starts)) if direction > 0 else \
                (before[-1] if before else -1)
        if not 0 <= index < len(tier.items):
            self.status(f"No {'next' if direction > 0 else 'previous'} item on {tier.name}")
            return
        self.select_item(tier.name, index)

    def select_item(self, name: str, index: int) -> None:
        tiers = self.editor.tiers
        tier = tiers.get(name) if tiers is not None else None
        if tier is None:
            return
        start, end = item_span(tier.items[index])
        doc = self.qdoc.document
        doc.set_selection((start, end) if end > start else None)
        doc.set_cursor(start)
        self.editor.choose(name, index)
        self.timeline.reveal(start, end)

    def step_tier(self, direction: int) -> None:
        names = self.editor.rows.names
        if not names:
            return
        current = names.index(self.editor.tier) if self.editor.tier in names else -1
        row = min(max(current + direction, 0), len(names) - 1) if current >= 0 else 0
        self.editor.choose(names[row], None)
        self.status(f"Tier {names[row]}")

    # -- editing ------------------------------------------------------------------------

    def boundary(self) -> None:
        """Praat's Enter: a boundary or a point at the cursor on the chosen tier; at an
        interval's edge (or with nothing to split) as before: edit the label, or add."""
        tier = self._tier()
        if tier is None:
            return
        t = self.qdoc.document.cursor
        if isinstance(tier, IntervalTier):
            inside = next((k for k, it in enumerate(tier.items)
                           if it.start + BOUNDARY_MARGIN_S < t < it.end - BOUNDARY_MARGIN_S), None)
            if inside is not None and self.editor.editable(tier.name):
                item = tier.items[inside]
                self.editor.ask_label(tier.name, t, item.end, "",
                                      lambda label: SplitInterval(tier.name, t, label))
                return
        elif self.editor.editable(tier.name):
            self.editor.add_at(tier.name, t, None)
            return
        self.editor.enter()

    def label_hotkey(self, k: int) -> None:
        """ELAN's CV hotkeys: entry ``k`` of the chosen tier's vocabulary on the chosen
        item, or a new item at the cursor."""
        tier = self._tier()
        if tier is None:
            return
        vocabulary = self.qdoc.document.template.vocabularies().get(tier.name)
        values = list(vocabulary.values) if vocabulary is not None else []
        if not 1 <= k <= len(values):
            self.status(f"{tier.name} has no vocabulary entry {k}"
                        + (f" (it has {len(values)})" if values else " (it has no vocabulary)"))
            return
        label = values[k - 1]
        if not self.editor.editable(tier.name):
            return
        if self.editor.chosen_item() is not None and self.editor.index is not None:
            self.editor.apply(Relabel(tier.name, self.editor.index, label))
            return
        t, doc = self.qdoc.document.cursor, self.qdoc.document
        if isinstance(tier, PointTier):
            self.editor.apply(AddPoint(tier.name, t, label))
            return
        span = span_for_new_interval(self.editor.tiers, tier.name, t, doc.selection)  # type: ignore[arg-type]
        if span is None:
            self.status(f"No room on {tier.name} at {t:.3f} s")
            return
        self.editor.apply(AddInterval(tier.name, span[0], span[1], label))

    def copy(self) -> bool:
        item = self.editor.chosen_item()
        if item is None or self.editor.tier is None:
            self.status("Nothing chosen to copy: click an interval or a point")
            return False
        start, end = item_span(item)
        text = f"{CLIPBOARD_TAG}\t{self.editor.tier}\t{start!r}\t{end!r}\t{item.label}"
        QGuiApplication.clipboard().setText(text)
        self.status(f"Copied {item.label!r} of {self.editor.tier}")
        return True

    def cut(self) -> None:
        if self.copy():
            self.editor.delete()

    def paste(self) -> None:
        tier = self._tier()
        if tier is None:
            return
        parts = QGuiApplication.clipboard().text().split("\t")
        if len(parts) == 5 and parts[0] == CLIPBOARD_TAG:
            start, end, label = float(parts[2]), float(parts[3]), parts[4]
        elif parts and parts[-1].strip() and "\n" not in parts[-1]:
            start = end = 0.0
            label = parts[-1].strip()  # plain text: a label at the cursor
        else:
            self.status("The clipboard holds no annotation")
            return
        t = self.qdoc.document.cursor
        edit: Edit = (AddPoint(tier.name, t, label) if isinstance(tier, PointTier)
                      else AddInterval(tier.name, t, t + max(end - start, 0.05), label))
        self.editor.apply(edit)

    def find(self) -> None:
        last = self.found[0] if self.found else ""
        text, ok = QInputDialog.getText(self.window, "Find label", "Label contains:", text=last)
        if ok and text:
            self.found = (text, "", -1)
            self.find_next()

    def find_next(self) -> None:
        if self.found is None:
            self.find()
            return
        text, at_tier, at_index = self.found
        tiers = self.editor.tiers
        if tiers is None:
            return
        hits: list[tuple[float, str, int]] = []
        for tier in tiers.tiers:
            items: tuple[Interval | Point, ...] = tier.items
            hits += [(item_span(item)[0], tier.name, k) for k, item in enumerate(items)
                     if text.lower() in item.label.lower()]
        hits.sort()
        if not hits:
            self.status(f"No label contains {text!r}")
            return
        current = next((n for n, (_, name, k) in enumerate(hits)
                        if (name, k) == (at_tier, at_index)), -1)
        _, name, index = hits[(current + 1) % len(hits)]
        self.found = (text, name, index)
        self.select_item(name, index)
        self.status(f"Found {text!r} on {name}")

