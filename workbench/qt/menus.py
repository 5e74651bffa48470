"""The File menu (open, save, import, export), the speech-source switch (Festival |
Recording), autosave and the recovery offer. The commands themselves are Qt-free
(``workbench/files.py``); this module only asks for file names and shows the outcome."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from PySide6.QtCore import QEvent, QObject, QTimer, Signal
from PySide6.QtGui import QAction, QActionGroup, QKeySequence
from PySide6.QtWidgets import (QInputDialog, QMainWindow, QMenu, QMessageBox,
                               QToolBar, QWidget)

from ruth_engine.align.text import text_markup
from ruth_engine.errors import RuthError
from workbench import files
from workbench.autosave import (Autosaver, pending_recovery, read_recovery, recovery_path,
                                set_aside)
from workbench.docfile import FESTIVAL, RECORDING, SUFFIX, Media, WorkbenchFile
from workbench.interchange import INTERCHANGE, export_interchange
from workbench.qt.model import QtDocument
from workbench.qt.recovery import RecoveryBanner
from workbench.qt.settings import RecentMenu, add_recent, ask_open, ask_save
from workbench.recording import is_recording, transcript_beside
from workbench.session import Session

POLL_MS = 250
OPEN_FILTER = ("Everything the workbench opens (*.ruthwb *.ruth *.json *.TextGrid *.textgrid "
               "*.eaf *.wav *.flac *.ogg *.aif *.aiff *.mp3 *.m4a *.mp4 *.mov *.mkv *.webm);;"
               f"Workbench documents (*{SUFFIX});;RUTH markup (*.ruth);;Schedules (*.json);;"
               "Praat TextGrid (*.TextGrid *.textgrid);;ELAN (*.eaf);;"
               "Recordings (*.wav *.flac *.ogg *.aif *.aiff *.mp3 *.m4a *.mp4 *.mov *.mkv *.webm);;"
               "All files (*)")
AUDIO_FILTER = ("Recordings (*.wav *.flac *.ogg *.aif *.aiff *.mp3 *.m4a *.mp4 *.mov *.mkv "
                "*.webm);;All files (*)")
ANNOTATION_FILTER = ("Annotations (*.ruth *.TextGrid *.textgrid *.eaf *.txt);;All files (*)")
FOOTAGE_FILTER = "Video (*.mp4 *.mov *.mkv *.webm *.avi *.m4v);;All files (*)"
EXPORTS = {".ruth": ("Markup…", "RUTH markup (*.ruth)"),
           ".textgrid": ("TextGrid…", "Praat TextGrid (*.TextGrid)"),
           ".eaf": ("EAF…", "ELAN annotation (*.eaf)"),
           ".json": ("Schedule JSON…", "Schedule (*.json)")}


def open_with_dialog(parent: QWidget, session: Session) -> None:
    """File ▸ Open…: any kind; a recording with no transcript beside it asks for one."""
    path = ask_open(parent, "open", "Open", OPEN_FILTER)
    if path is not None:
        open_path(parent, session, path)


def open_path(parent: QWidget, session: Session, path: Path) -> None:
    """Open a file of any kind, as File ▸ Open does (also for recent files and drops)."""
    if is_recording(path) and transcript_beside(path) is None and \
            pending_recovery(path) is None:
        text, ok = QInputDialog.getText(parent, "Transcript", f"What is said in {path.name}?")
        if ok and text.strip():
            files.open_recording(session, path, text_markup(text, "<typed>"), plain=True)
        return
    session.open(path)


class FileActions(QObject):
    """Installs the File menu and the source switch on ``window``; runs autosave."""

    recovery_offered = Signal(object)  # Path of the recovery file
    saved = Signal(object)  # Path

    def __init__(self, window: QMainWindow, session: Session, qdoc: QtDocument) -> None:
        super().__init__(window)
        self.window, self.session, self.qdoc = window, session, qdoc
        self.actions: dict[str, QAction] = {}
        self.autosaver = Autosaver(self._snapshot, recovery_path(None))
        self._offset_wired = False
        self.offer: tuple[Path, WorkbenchFile] | None = None
        self.banner = RecoveryBanner()
        self._menu()
        self._source_bar()
        self._banner_bar()
        self._timer = QTimer(self)
        self._timer.timeout.connect(self.autosaver.poll)
        self._timer.start(POLL_MS)
        session.opened.connect(self._opened)
        qdoc.loaded.connect(self._first_speech)
        self._reclean = False
        session.media_changed.connect(self._show_media)
        session.media_changed.connect(lambda _m: self._changed())
        qdoc.markup.connect(lambda _m: self._changed())
        qdoc.tiers.connect(lambda _t: self._changed())  # a coded time moved: markup the same
        self.banner.accepted.connect(self.recover)
        self.banner.discarded.connect(self.discard_recovery)
        self.ask_on_close = True
        self.close_box: QMessageBox | None = None  # the Save / Discard / Cancel question
        window.installEventFilter(self)
        self._retitle()

    # -- unsaved edits --------------------------------------------------------------------

    @property
    def modified(self) -> bool:
        """Edits not saved in any file (the title says so with *)."""
        return self.autosaver.modified

    def _changed(self) -> None:
        self.autosaver.changed()
        self._retitle()

    def _retitle(self) -> None:
        path = self.session.document.path
        name = path.name if path is not None else "untitled"
        self.window.setWindowTitle(f"{name}[*] — RUTH Workbench")
        self.window.setWindowModified(self.modified)

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        """Closing the window (its close button, Ctrl+Q) with unsaved edits asks first."""
        if watched is self.window and event.type() == QEvent.Type.Close and \
                self.ask_on_close and not getattr(self.window, "closing_for_good", False) \
                and not self.may_close():
            event.ignore()
            return True
        return False

    def may_close(self) -> bool:
        """Save / Discard / Cancel when there are unsaved edits; True when the window may
        close (saved, or the edits discarded: their recovery file goes too)."""
        if not self.modified:
            return True
        path = self.session.document.path
        name = path.name if path is not None else "the untitled document"
        box = QMessageBox(QMessageBox.Icon.Warning, "Unsaved edits",
                          f"Save the edits of {name} before closing?",
                          QMessageBox.StandardButton.Save | QMessageBox.StandardButton.Discard
                          | QMessageBox.StandardButton.Cancel, self.window)
        box.setInformativeText("Discarded edits cannot be recovered. Until you choose, they "
                               f"are kept in {self.autosaver.target}.")
        box.setDefaultButton(QMessageBox.StandardButton.Save)
        self.close_box = box  # tests answer it
        answer = box.exec()
        self.close_box = None
        if answer == QMessageBox.StandardButton.Save:
            return self.save()
        if answer == QMessageBox.StandardButton.Discard:
            self.autosaver.discard()
            self.autosaver.clean(remove=True)  # nothing left to save
            return True
        return False

    # -- building -----------------------------------------------------------------------

    def _add(self, menu: QMenu, name: str, text: str, slot: Callable[[], object],
             shortcut: str | None = None) -> QAction:
        action = QAction(text, self.window)
        if shortcut:
            action.setShortcut(QKeySequence(shortcut))
        action.triggered.connect(lambda _checked=False: slot())
        menu.addAction(action)
        self.window.addAction(action)  # its shortcut works while the menu is closed
        self.actions[name] = action
        return action

    def _menu(self) -> None:
        bar = self.window.menuBar()
        menu = QMenu("&File", bar)
        first = bar.actions()[0] if bar.actions() else None
        bar.insertMenu(first, menu) if first is not None else bar.addMenu(menu)
        opener = getattr(self.window, "actions_by_name", {}).get("open")
        if opener is not None:  # the tool bar's Open… (Ctrl+O), one action for both, which
            opener.triggered.disconnect()  # now opens every kind, recordings included
            opener.triggered.connect(lambda _c=False: open_with_dialog(self.window, self.session))
            menu.addAction(opener)
            self.actions["open"] = opener
        else:
            self._add(menu, "open", "Open…", lambda: open_with_dialog(self.window, self.session),
                      "Ctrl+Shift+O")
        self.recent = RecentMenu(menu.addMenu("Open recent"),
                                 lambda p: open_path(self.window, self.session, p))
        self._add(menu, "open_recording", "Open recording…", self.open_recording_dialog)
        self._add(menu, "attach_recording", "Attach recording…", self.attach_recording_dialog)
        from workbench.qt.aligndialog import AlignmentActions  # language, aligner, misfits

        self.alignment = AlignmentActions(self.window, self.session, self.qdoc, self._add, menu,
                                          self._changed)
        self._add(menu, "open_footage", "Open footage…", self.open_footage_dialog)
        menu.addSeparator()
        self._add(menu, "save", "Save", self.save, "Ctrl+S")
        self._add(menu, "save_as", "Save as…", self.save_as_dialog, "Ctrl+Shift+S")
        menu.addSeparator()
        self._add(menu, "import", "Import annotations…", self.import_dialog, "Ctrl+Shift+I")
        from workbench.qt.measured import MeasuredImport  # measured face tracks under the tiers

        self.measured = MeasuredImport(self.window, menu.addMenu("Import"), self._add,
                                       lambda title, f: self._ask(title, f), self._say)
        export = menu.addMenu("Export")
        for suffix, (text, _) in EXPORTS.items():
            self._add(export, f"export{suffix}", text,
                      lambda s=suffix: self.export_dialog(s))  # type: ignore[misc]
        self._add(export, "export_video", "Video…", self.export_video_dialog, "Ctrl+E")
        export.addSeparator()  # the face to other tools (docs/interchange.md)
        for fmt, (text, _f, _s) in INTERCHANGE.items():
            self._add(export, f"export_{fmt}", text,
                      lambda f=fmt: self.export_interchange_dialog(f))  # type: ignore[misc]
        menu.addSeparator()
        self._add(menu, "quit", "Quit", self.window.close, "Ctrl+Q")

    def _source_bar(self) -> None:
        bar = QToolBar("Speech")
        bar.setObjectName("speech-bar")
        bar.setMovable(False)
        group = QActionGroup(bar)
        group.setExclusive(True)
        for mode, text, tip in ((FESTIVAL, "Festival", "RUTH's own speech, synthesised"),
                                (RECORDING, "Recording", "the recorded speaker, aligned")):
            action = QAction(text, bar)
            action.setCheckable(True)
            action.setToolTip(f"Speech from {tip}, on the same annotations")
            action.triggered.connect(lambda _c=False, m=mode: files.set_mode(self.session, m))
            group.addAction(action)
            bar.addAction(action)
            self.actions[f"mode_{mode}"] = action
        self.window.addToolBar(bar)
        self._show_media(self.session.media)

    def _banner_bar(self) -> None:
        self.banner_bar = QToolBar("Recovery")
        self.banner_bar.setObjectName("recovery-bar")
        self.banner_bar.setMovable(False)
        self.banner_bar.addWidget(self.banner)
        self.window.addToolBarBreak()
        self.window.addToolBar(self.banner_bar)
        self.banner_bar.setVisible(False)

    def _show_media(self, media: Media) -> None:
        self.actions[f"mode_{media.mode}"].setChecked(True)
        self.actions[f"mode_{RECORDING}"].setEnabled(self.session.recording is not None)
        self._show_footage(media)

    def _show_footage(self, media: Media) -> None:
        """The document's footage beside the viewport, its offset in the spin box."""
        footage = getattr(self.window, "footage", None)
        panel = getattr(self.window, "footage_panel", None)
        if footage is None or panel is None:
            return
        if not self._offset_wired:
            panel.offset.valueChanged.connect(self._offset_edited)
            self._offset_wired = True
        shown = files.shown_footage(media)
        if shown != footage.path:
            self.window.set_footage(shown, media.footage_offset_s)  # type: ignore[attr-defined]
        if abs(panel.offset.value() - media.footage_offset_s) > 1e-9:
            panel.offset.blockSignals(True)
            panel.offset.setValue(media.footage_offset_s)
            panel.offset.blockSignals(False)
            footage.set_offset(media.footage_offset_s)
        self.measured.redraw()  # the measured rows follow the footage's offset

    def _offset_edited(self, value: float) -> None:
        if abs(value - self.session.media.footage_offset_s) > 1e-9:
            files.set_footage(self.session, self.session.media.footage, value)

    def open_footage_dialog(self) -> None:
        """File ▸ Open footage…: the video of the recording being coded, beside the face."""
        chosen = ask_open(self.window, "footage", "Open footage", FOOTAGE_FILTER)
        name = str(chosen) if chosen is not None else ""
        if name:
            files.set_footage(self.session, Path(name))

    def export_video_dialog(self) -> None:
        """File ▸ Export ▸ Video…: the face with its speech (beside the footage, if any)."""
        if self.session.document.loaded is None:
            self.window.statusBar().showMessage("Nothing to export yet: no speech is loaded")
            return
        chosen = ask_save(self.window, "export", "Export video", "Video (*.mp4)")
        name = str(chosen) if chosen is not None else ""
        if name:
            path = Path(name) if name.lower().endswith(".mp4") else Path(name + ".mp4")
            self.window.export_video(path)  # type: ignore[attr-defined]

    def export_interchange_dialog(self, fmt: str) -> None:
        """File ▸ Export ▸ glTF, ARKit CSV, mouth cues, BML or web page."""
        text, filter_, suffix = INTERCHANGE[fmt]
        current = self.session.document.path
        name = str(current.with_suffix(suffix)) if current is not None else f"ruth{suffix}"
        path = self._ask(f"Export {text.rstrip('…')}", filter_, True, name)
        if path is not None:
            self.export_interchange(fmt, path)

    def export_interchange(self, fmt: str, path: Path) -> Path | None:
        loaded = self.session.document.loaded
        if loaded is None:
            self._say("Nothing to export yet: no speech is loaded")
            return None
        try:
            written = export_interchange(loaded, fmt, path)
        except (OSError, RuthError) as exc:
            self._say(f"Not exported: {exc}")
            return None
        self._say(f"Exported {written}")
        return written

    # -- autosave and recovery ----------------------------------------------------------

    def _snapshot(self) -> WorkbenchFile | None:
        return files.snapshot(self.session, self.session.document.path)

    def _opened(self, path: Path) -> None:
        add_recent(path)
        self.offer = None
        self.banner_bar.setVisible(False)
        pending = pending_recovery(path)
        try:
            found = read_recovery(pending) if pending is not None else None
        except (OSError, RuthError) as exc:
            assert pending is not None
            kept = set_aside(pending)
            self._say(f"The recovery file of {path.name} cannot be read ({exc}); it is kept "
                      f"as {kept}")
            found = None
        self.autosaver.clean(recovery_path(path), remove=found is None)
        self._reclean = True  # an offer taken at once (--recover) sets it back
        if pending is not None and found is not None:
            self.offer = (pending, found)
            self.banner.offer(path, pending)
            self.banner_bar.setVisible(True)
            if is_recording(path) and transcript_beside(path) is None:
                # an untitled recording: its recovery is all there is of its coding
                self.recover()
            self.recovery_offered.emit(pending)
        self._retitle()

    def _first_speech(self, _loaded: object) -> None:
        """The document of a file just opened takes the markup of its tiers with the first
        speech: that is still the file as opened, not an edit."""
        if self._reclean:
            self._reclean = False
            self.autosaver.clean(remove=self.offer is None)
            self._retitle()

    def recover(self) -> None:
        """Take the edits offered: the document as autosaved, still saved under its name."""
        if self.offer is None:
            return
        recovery, doc = self.offer
        self.offer = None
        self._reclean = False
        self.banner_bar.setVisible(False)
        # autosaved again once its speech comes and the document takes the markup
        files.open_document(self.session, doc, self.session.document.path, announce=False)
        self.autosaver.mark_unsaved()  # until saved or discarded, the recovery file stays
        self._retitle()
        self._say(f"Recovered the autosaved edits ({recovery.name}); save to keep them")

    def discard_recovery(self) -> None:
        if self.offer is not None:
            self.offer[0].unlink(missing_ok=True)
        self.offer = None
        self.banner_bar.setVisible(False)

    def close(self) -> None:
        """The workbench ends: the recovery file goes only when nothing is unsaved (one on
        offer, or holding edits neither saved nor discarded, stays for the next start)."""
        self._timer.stop()
        self.ask_on_close = False
        self.window.removeEventFilter(self)
        if self.offer is None and not self.modified:
            self.autosaver.discard()
        elif self.modified:
            self.autosaver.write_now()

    # -- commands -----------------------------------------------------------------------

    def _say(self, text: str) -> None:
        self.session.document.status_changed.emit(text)

    def _ask(self, title: str, filter_: str, save: bool = False, name: str = "") -> Path | None:
        kind = "save" if save else "open"
        return (ask_save(self.window, kind, title, filter_, name) if save
                else ask_open(self.window, kind, title, filter_))

    def save(self) -> bool:
        path = self.session.document.path
        if path is None or path.suffix.lower() != SUFFIX:
            return self.save_as_dialog()
        return self.save_as(path)

    def save_as_dialog(self) -> bool:
        current = self.session.document.path
        name = str(current.with_suffix(SUFFIX)) if current is not None else f"untitled{SUFFIX}"
        path = self._ask("Save workbench document", f"Workbench documents (*{SUFFIX})", True, name)
        return self.save_as(path) if path is not None else False

    def save_as(self, path: Path) -> bool:
        if path.suffix.lower() != SUFFIX:
            path = path.with_name(path.name + SUFFIX)
        try:
            files.save(self.session, path)
        except (OSError, RuthError) as exc:
            self._say(f"Not saved: {exc}")
            return False
        before = self.autosaver.target  # the untitled (or other) document's recovery goes
        self.autosaver.clean(recovery_path(path))
        if before != self.autosaver.target:
            before.unlink(missing_ok=True)
        self.offer = None
        self.banner_bar.setVisible(False)
        self._retitle()
        self._say(f"Saved {path}")
        self.saved.emit(path)
        return True

    def save_copy(self, path: Path) -> bool:
        """Write the document to ``path`` without making it the document's file."""
        try:
            doc = files.snapshot(self.session)
            if doc is None:
                raise files.NothingToExport(f"{path}: nothing to save (no annotations)")
            from workbench.docfile import save_document

            save_document(doc, path)
        except (OSError, RuthError) as exc:
            self._say(f"Not saved: {exc}")
            return False
        return True

    def open_recording_dialog(self) -> None:
        audio = self._ask("Open recording", AUDIO_FILTER)
        if audio is None:
            return
        transcript = transcript_beside(audio)
        if transcript is not None or pending_recovery(audio) is not None:
            self.session.open(audio)  # with its transcript, or its autosaved coding
            return
        text, ok = QInputDialog.getText(self.window, "Transcript", f"What is said in {audio.name}?")
        if ok and text.strip():
            files.open_recording(self.session, audio, text_markup(text, "<typed>"), plain=True)

    def attach_recording_dialog(self) -> None:
        audio = self._ask("Attach a recording of these annotations", AUDIO_FILTER)
        if audio is not None:
            files.attach_recording(self.session, audio)

    def import_dialog(self) -> None:
        path = self._ask("Import annotations", ANNOTATION_FILTER)
        if path is not None:
            self.import_file(path)

    def import_file(self, path: Path) -> int | None:
        try:
            return files.import_annotation(self.session, path)
        except (OSError, RuthError) as exc:
            self._say(f"Cannot import {path}: {exc}")
            return None

    def export_dialog(self, suffix: str) -> None:
        current = self.session.document.path
        name = str(current.with_suffix(suffix)) if current is not None else f"untitled{suffix}"
        path = self._ask(f"Export {EXPORTS[suffix][0].rstrip('…')}", EXPORTS[suffix][1], True, name)
        if path is not None:
            self.export_file(path if path.suffix else path.with_suffix(suffix))

    def export_file(self, path: Path) -> bool:
        try:
            warnings = files.export(self.session, path)
        except (OSError, RuthError) as exc:
            self._say(f"Not exported: {exc}")
            return False
        self._say(f"Exported {path}" + "".join(f"; note: {w}" for w in warnings[:1]))
        return True
