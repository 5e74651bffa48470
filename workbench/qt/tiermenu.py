"""Tier management: add, rename, delete and reorder tiers (interval or point), from the Tier
menu and from the tier rows' context menu (a right click on a row). Each is one of the
document's undoable edits (``workbench.edits``: AddTier, RenameTier, DeleteTier, MoveTier);
the tiers are saved in the document and every export as they are."""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import QObject, QPoint
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QInputDialog, QMainWindow, QMenu, QWidget

from ruth_engine.tiers.vocabulary import Vocabulary
from workbench import vocabularies
from workbench.edits import AddTier, DeleteTier, Edit, MoveTier, RenameTier
from workbench.qt.model import QtDocument
from workbench.qt.tieredit import TierEditor

# (name, text, what it does to the chosen tier)
COMMANDS = (("add_interval", "Add interval tier…"), ("add_point", "Add point tier…"),
            ("rename", "Rename tier…"), ("delete", "Delete tier"),
            ("up", "Move tier up"), ("down", "Move tier down"),
            ("vocabulary", "Set vocabulary…"))

Ask = Callable[[QWidget, str, str, str], tuple[str, bool]]
Pick = Callable[[QWidget, str, str, list[str], int], tuple[str, bool]]
FREE, OWN = "(none: free labels)", "The coder's own list…"


def ask_name(parent: QWidget, title: str, label: str, text: str) -> tuple[str, bool]:
    return QInputDialog.getText(parent, title, label, text=text)


def pick_item(parent: QWidget, title: str, label: str, items: list[str],
              current: int) -> tuple[str, bool]:
    return QInputDialog.getItem(parent, title, label, items, current, False)


class TierMenu(QObject):
    """The Tier menu and the rows' context menu, acting on the chosen tier."""

    def __init__(self, window: QMainWindow, qdoc: QtDocument, editor: TierEditor,
                 ask: Ask = ask_name, pick: Pick = pick_item) -> None:
        super().__init__(window)
        self.window, self.qdoc, self.editor, self.ask, self.pick = window, qdoc, editor, ask, pick
        self.actions: dict[str, QAction] = {}
        self.menu = window.menuBar().addMenu("&Tier")
        for name, text in COMMANDS:
            action = QAction(text, window)
            action.triggered.connect(lambda _c=False, n=name: self.run(n))
            self.menu.addAction(action)
            self.actions[name] = action
        self.context: QMenu | None = None
        self.menu.aboutToShow.connect(self._enable)
        editor.context_requested.connect(self.popup)

    @property
    def chosen(self) -> str | None:
        return self.editor.tier

    def _enable(self) -> None:
        tiers = self.qdoc.document.tiers
        names = tiers.names if tiers is not None else ()
        chosen = self.chosen if self.chosen in names else None
        for name, action in self.actions.items():
            needs_tier = name not in ("add_interval", "add_point")
            action.setEnabled(tiers is not None and (chosen is not None or not needs_tier))
        if chosen is not None:
            k = names.index(chosen)
            self.actions["up"].setEnabled(k > 0)
            self.actions["down"].setEnabled(k < len(names) - 1)
            self.actions["rename"].setText(f"Rename tier {chosen!r}…")
            self.actions["delete"].setText(f"Delete tier {chosen!r}")
        else:
            self.actions["rename"].setText("Rename tier…")
            self.actions["delete"].setText("Delete tier")

    def popup(self, tier: str, at: QPoint) -> None:
        """The context menu of tier row ``tier`` at screen position ``at``."""
        if self.editor.tier != tier:
            self.editor.choose(tier, None)
        self._enable()
        menu = QMenu(self.window)
        keys = getattr(self.window, "actions_by_name", {})
        item = self.editor.chosen_item()
        if item is not None:  # the annotation right-clicked: its own commands first
            menu.addSection(f"{item.label!r} on {tier}")
            for name in ("edit_label", "cut", "copy"):
                if name in keys:
                    menu.addAction(keys[name])
            delete = menu.addAction("Delete annotation")
            delete.triggered.connect(lambda _c=False: self.editor.delete())
            labels = self._label_menu(menu, keys)
            if labels is not None:
                menu.addMenu(labels)
        for name in ("paste", "boundary"):
            if name in keys:
                menu.addAction(keys[name])
        menu.addSection(f"Tier {tier}")
        for name, _ in COMMANDS:
            menu.addAction(self.actions[name])
        self.context = menu
        menu.popup(at)

    def _label_menu(self, parent: QMenu, keys: dict[str, QAction]) -> QMenu | None:
        """Label with ▸ the tier's vocabulary (the label hotkeys 1 … 9)."""
        name = self.editor.tier
        vocabulary = self.qdoc.document.template.vocabularies().get(name or "")
        if vocabulary is None:
            return None
        menu = QMenu("Label with", parent)
        for k, value in enumerate(vocabulary.values[:9], 1):
            action = keys.get(f"label_{k}")
            if action is not None:
                entry = menu.addAction(f"{value}\t{k}")
                entry.triggered.connect(action.trigger)
        return menu

    def choose_vocabulary(self, tier: str) -> bool:
        """Tier ▸ Set vocabulary…: none (free labels), one the template defines, or the
        coder's own list; kept in the document's settings (workbench.vocabularies)."""
        doc = self.qdoc.document
        template = doc.template
        current = template.vocabularies().get(tier)
        ids = list(vocabularies.known(template))
        choices = [FREE] + [f"{i}: {vocabularies.known(template)[i].description}" for i in ids]
        choices.append(OWN)
        at = 1 + ids.index(current.id) if current is not None and current.id in ids else \
            (len(choices) - 1 if current is not None else 0)
        chosen, ok = self.pick(self.window, "Set vocabulary", f"Labels of tier {tier!r}:",
                               choices, at)
        if not ok:
            return False
        vocabulary: Vocabulary | None
        if chosen == FREE:
            vocabulary = None
        elif chosen == OWN:
            text, ok = self.ask(self.window, "Own vocabulary",
                                f"The labels of {tier!r}, in coding order, separated by commas:",
                                ", ".join(current.values) if current is not None else "")
            if not ok:
                return False
            vocabulary = vocabularies.custom(tier, text.split(","))
            if not vocabulary.entries:
                doc.status_changed.emit("No labels given: the vocabulary is unchanged")
                return False
        else:
            vocabulary = vocabularies.known(template)[chosen.split(":", 1)[0]]
        self.set_vocabulary(tier, vocabulary)
        return True

    def set_vocabulary(self, tier: str, vocabulary: Vocabulary | None) -> None:
        doc = self.qdoc.document
        settings = getattr(self.window, "session").settings
        settings[vocabularies.PREFIX + tier] = vocabularies.setting_of(vocabulary, doc.template)
        doc.set_template(vocabularies.with_vocabulary(doc.template, doc.tiers, tier, vocabulary))
        what = "free labels" if vocabulary is None else ", ".join(vocabulary.values[:8]) + \
            (" …" if len(vocabulary.values) > 8 else "")
        doc.status_changed.emit(f"Tier {tier}: {what}")

    def run(self, command: str) -> bool:
        """Do ``command`` on the chosen tier; False when nothing was done (refused, said on
        the status bar, or cancelled)."""
        doc = self.qdoc.document
        tiers = doc.tiers
        if tiers is None:
            doc.status_changed.emit("No tiers yet: open or import an annotation first")
            return False
        chosen = self.chosen if self.chosen in tiers.names else None
        below = tiers.names.index(chosen) + 1 if chosen is not None else None
        edit: Edit | None = None
        if command in ("add_interval", "add_point"):
            kind = "interval" if command == "add_interval" else "point"
            name, ok = self.ask(self.window, f"Add {kind} tier", f"Name of the new {kind} tier:",
                                "")
            if ok and name.strip():
                edit = AddTier(name.strip(), kind, below)
        elif chosen is None:
            doc.status_changed.emit("Choose a tier first (click its row)")
            return False
        elif command == "rename":
            name, ok = self.ask(self.window, "Rename tier", f"New name of tier {chosen!r}:",
                                chosen)
            if ok and name.strip() and name.strip() != chosen:
                edit = RenameTier(chosen, name.strip())
        elif command == "vocabulary":
            return self.choose_vocabulary(chosen)
        elif command == "delete":
            edit = DeleteTier(chosen)
        elif command in ("up", "down"):
            k = tiers.names.index(chosen)
            edit = MoveTier(chosen, k - 1 if command == "up" else k + 1)
        if edit is None or not doc.edit(edit):
            return False
        after = doc.tiers
        if isinstance(edit, (AddTier, RenameTier)) and after is not None:
            self.editor.choose(edit.name if isinstance(edit, AddTier) else edit.new, None)
        elif isinstance(edit, MoveTier):
            self.editor.choose(chosen, None)
        doc.status_changed.emit(f"Done: {edit.text} (Ctrl+Z undoes it)")
        return True
