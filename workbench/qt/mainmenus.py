"""The Edit, View, Play and Help menus (File is ``workbench.qt.menus``): every action of the
window reachable from the menu bar, with the keys of ``workbench.qt.keys``."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QAction
from PySide6.QtWidgets import (QDialog, QDialogButtonBox, QHeaderView, QMainWindow, QMenu,
                               QMessageBox, QTableWidget, QTableWidgetItem, QVBoxLayout, QWidget)

from workbench.qt.keys import KEYS, cheat_sheet
from workbench.qt.layout import arrange
from workbench.qt.pitchrange import (CEILING_KEY, FLOOR_KEY, PitchSettingsDialog,
                                     pitch_range)
from workbench.qt.timeline import TimelineView

EDIT = ("undo", "redo", None, "cut", "copy", "paste", None, "find", "find_next", None,
        "boundary", "edit_label", None, "previous_item", "next_item", "tier_up", "tier_down")
VIEW = ("zoom_in", "zoom_out", "zoom_selection", "zoom_all", "zoom_back")
PLAY = ("play_stop", "play_window", "play_pause", None, "play", "play_selection", "stop",
        "loop")


def install_menus(window: QMainWindow, actions: dict[str, QAction],
                  timeline: TimelineView) -> dict[str, QMenu]:
    bar = window.menuBar()
    menus = {name: bar.addMenu(f"&{name}") for name in ("Edit", "View", "Play", "Help")}
    _fill(menus["Edit"], actions, EDIT)
    labels = menus["Edit"].addMenu("Label with vocabulary entry")
    _fill(labels, actions, tuple(b.name for b in KEYS if b.name.startswith("label_")))
    rows = menus["View"].addMenu("Rows")
    for name, text, on, slot in (
            ("show_spectrogram", "Spectrogram", True, timeline.show_spectrogram),
            ("show_intensity", "Intensity", False, timeline.spectrogram.show_intensity),
            ("show_formants", "Formants", False, timeline.spectrogram.show_formants)):
        action = QAction(text, window)
        action.setCheckable(True)
        action.setChecked(on)
        action.toggled.connect(slot)
        rows.addAction(action)
        actions[name] = action
    layout = menus["View"].addMenu("Layout")
    for name, text, side in (("layout_side_by_side", "Face and footage side by side", True),
                             ("layout_stacked", "Face above footage", False)):
        action = QAction(text, window)
        action.triggered.connect(lambda _c=False, s=side: arrange(window, window.docks, s))  # type: ignore[attr-defined]
        layout.addAction(action)
        actions[name] = action
    panes = menus["View"].addMenu("Panes")
    for dock in window.docks.all():  # type: ignore[attr-defined]
        panes.addAction(dock.toggleViewAction())
    pitch = QAction("Pitch settings…", window)
    pitch.triggered.connect(lambda _c=False: ask_pitch_settings(window, timeline))
    menus["View"].addAction(pitch)
    actions["pitch_settings"] = pitch
    menus["View"].addSeparator()
    _fill(menus["View"], actions, VIEW)
    _fill(menus["Play"], actions, PLAY)
    shortcuts = QAction("Keyboard shortcuts…", window)
    shortcuts.setShortcut("F1")
    shortcuts.triggered.connect(lambda _c=False: show_cheat_sheet(window))
    window.addAction(shortcuts)
    actions["shortcuts"] = shortcuts
    about = QAction("About RUTH Workbench", window)
    about.triggered.connect(lambda _c=False: QMessageBox.about(window, "RUTH Workbench", about_text()))
    actions["about"] = about
    menus["Help"].addActions([shortcuts, about])
    return menus


def ask_pitch_settings(window: QMainWindow, timeline: TimelineView) -> None:
    """View ▸ Pitch settings…: the document's pitch range, as in Praat."""
    session = window.session  # type: ignore[attr-defined]
    dialog = PitchSettingsDialog(*pitch_range(session.settings), parent=window)
    if dialog.exec() == QDialog.DialogCode.Accepted:
        set_pitch_settings(session, timeline, *dialog.values())


def set_pitch_settings(session: object, timeline: TimelineView, floor: float,
                       ceiling: float) -> None:
    settings = session.settings  # type: ignore[attr-defined]
    settings[FLOOR_KEY], settings[CEILING_KEY] = floor, ceiling
    timeline.set_pitch_range(*pitch_range(settings))


def _fill(menu: QMenu, actions: dict[str, QAction], names: tuple[str | None, ...]) -> None:
    for name in names:
        if name is None:
            menu.addSeparator()
        elif name in actions:
            menu.addAction(actions[name])


def about_text() -> str:
    """Help > About (the version read from the metadata when asked for, not at start-up)."""
    from ruth_engine import __version__

    return (f"<b>RUTH Workbench</b> {__version__}<br>After DeCarlo, Stone, Revilla and Venditti "
            "(2004), <i>Specifying and animating facial signals for discourse in embodied "
            "conversational agents</i>.<br>GPL-3.0-or-later.")


class CheatSheet(QDialog):
    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Keyboard shortcuts")
        rows = cheat_sheet()
        self.table = QTableWidget(len(rows), 2)
        self.table.setHorizontalHeaderLabels(["keys", "what they do"])
        for r, (keys, what) in enumerate(rows):
            for c, text in enumerate((keys, what)):
                item = QTableWidgetItem(text)
                item.setFlags(Qt.ItemFlag.ItemIsEnabled | Qt.ItemFlag.ItemIsSelectable)
                self.table.setItem(r, c, item)
        header = self.table.horizontalHeader()
        header.setSectionResizeMode(0, QHeaderView.ResizeMode.ResizeToContents)
        header.setSectionResizeMode(1, QHeaderView.ResizeMode.Stretch)
        self.table.verticalHeader().setVisible(False)
        self.table.setWordWrap(True)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close)
        buttons.rejected.connect(self.reject)
        layout = QVBoxLayout(self)
        layout.addWidget(self.table)
        layout.addWidget(buttons)
        self.resize(860, 640)


def show_cheat_sheet(parent: QWidget) -> CheatSheet:
    dialog = CheatSheet(parent)
    dialog.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
    dialog.show()
    return dialog
