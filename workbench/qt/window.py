"""The main window: timeline (waveform, pitch, tiers) on the left, the RUTH viewport and
its panels on the right, the transport in the tool bar."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from PySide6.QtCore import Qt, QTimer
from PySide6.QtCore import QMimeData
from PySide6.QtGui import (QAction, QCloseEvent, QDragEnterEvent, QDropEvent, QKeySequence,
                           QResizeEvent)
from PySide6.QtWidgets import (QFileDialog, QLabel, QMainWindow, QProgressBar, QSizePolicy, QSplitter,
                               QHBoxLayout, QTabWidget, QToolBar, QVBoxLayout, QWidget)

from workbench.docfile import RECORDING
from workbench.qt.coded import Comparison
from workbench.qt.tiermenu import TierMenu
from workbench.qt.export import VideoExport, export_document
from workbench.qt.facefirst import AfterFace
from workbench.qt.footage import Footage, FootagePanel
from workbench.qt.keys import EditorKeys
from workbench import vocabularies
from workbench.qt.layout import make_docks
from workbench.qt.pitchrange import pitch_range
from workbench.qt.menus import open_path
from workbench.qt.settings import save_window
from workbench.qt.mainmenus import install_menus
from workbench.qt.model import QtDocument, SpeechAfterEdits
from workbench.qt.panels import FaceTable, MarkupText, ProblemList, problem_dock, undo_actions
from workbench.qt.playback import Playback
from workbench.qt.timeline import TimelineView
from workbench.qt.viewport import Viewport, make_viewport
from workbench.session import Session
from workbench.tiers import document_template

class AspectBox(QWidget):
    """Holds one widget at the 4:3 of RUTH's video frames, centred in whatever space it gets."""

    def __init__(self, child: QWidget, aspect: float = 4 / 3) -> None:
        super().__init__()
        self.child = child
        self.aspect = aspect
        child.setParent(self)
        self.setMinimumSize(240, 180)
        policy = QSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Preferred)
        policy.setHeightForWidth(True)
        self.setSizePolicy(policy)

    def hasHeightForWidth(self) -> bool:
        return True

    def heightForWidth(self, width: int) -> int:
        return round(width / self.aspect)

    def resizeEvent(self, event: QResizeEvent) -> None:
        w, h = self.width(), self.height()
        cw = min(w, round(h * self.aspect))
        ch = min(h, round(cw / self.aspect))
        self.child.setGeometry((w - cw) // 2, (h - ch) // 2, cw, ch)
        super().resizeEvent(event)


BUSY_BAR_AFTER_MS = 250  # a request still unanswered this long shows the busy bar
SLOW_REFRESH_MS = 250  # the face table and the frame counter, while playing
FILE_FILTER = "RUTH markup or schedule (*.ruth *.json);;All files (*)"
VIDEO_SUFFIXES = {".mp4", ".mov", ".mkv", ".webm", ".avi", ".m4v"}


def dropped_files(data: QMimeData) -> list[Path]:
    """The local files of a drag, existing ones only."""
    return [Path(url.toLocalFile()) for url in data.urls()
            if url.isLocalFile() and Path(url.toLocalFile()).is_file()]


class MainWindow(QMainWindow):
    def __init__(self, qdoc: QtDocument, session: Session, playback: Playback) -> None:
        super().__init__()
        self.qdoc = qdoc
        self.session = session
        self.playback = playback
        self.closing_for_good = False  # set when the program itself ends (nothing asked)
        # The viewport hears of a new result before the timeline, whose re-layout waits
        # until the new face is painted (workbench.qt.facefirst).
        self.viewport: Viewport = make_viewport(qdoc)
        self.timeline = TimelineView(qdoc)
        self.after_face = AfterFace(self.viewport, self, busy=lambda: qdoc.document.busy)
        qdoc.busy.connect(self.after_face.busy_changed)
        self.timeline.later = self.after_face.call
        self.viewport.attach_playback(playback.state, playback.clock)
        self.footage = Footage(qdoc, playback, self)
        self.footage_panel = FootagePanel(self.footage)
        self.face_table = FaceTable(qdoc)
        self.markup_text = MarkupText(qdoc)
        self.time_label = QLabel()
        self.busy_bar = QProgressBar()
        self.setCentralWidget(self._central())
        self.actions_by_name: dict[str, QAction] = {}
        self.keys = EditorKeys(self, self.timeline, playback, self.statusBar().showMessage)
        self.actions_by_name.update(self.keys.actions)
        self._tool_bar()
        self.menus = install_menus(self, self.actions_by_name, self.timeline)
        self._status_bar()
        self.problem_list = ProblemList(qdoc)
        self.problem_dock = problem_dock(self, self.problem_list)
        # by rule | as coded, and coded vs predicted (its table made after the new face)
        self.comparison = Comparison(self, qdoc, self.after_face.call)
        self.tier_menu = TierMenu(self, qdoc, self.timeline.editor)  # add, rename, delete, move
        for menu in (self.tier_menu.menu, self.comparison.menu):  # File Edit View Tier Face Play Help
            self.menuBar().insertMenu(self.menus["Play"].menuAction(), menu)
        self.speech_after_edits = SpeechAfterEdits(
            qdoc, session.resynthesise, parent=self,
            at_once=lambda: session.media.mode == RECORDING and session.recording is not None)
        qdoc.cursor.connect(self._show_time)
        qdoc.cursor.connect(self._follow)
        qdoc.selection.connect(self._show_time)
        qdoc.loaded.connect(self._show_time)
        qdoc.markup.connect(self._retitle)
        qdoc.status.connect(self.statusBar().showMessage)
        qdoc.busy.connect(self._show_busy)
        playback.state.connect(self._show_playing)
        self.setAcceptDrops(True)
        session.opened.connect(self._opened)
        self._retitle()
        self._show_time()

    def _central(self) -> QWidget:
        """The timeline in the middle; the face, the footage, the face table and the markup
        in docks that can be resized, moved, tabbed and detached (workbench.qt.layout)."""
        self.docks = make_docks(self, AspectBox(self.viewport), self.footage_panel,
                                self.face_table, self.markup_text)
        return self.timeline

    def _action(self, name: str, text: str, slot: object, shortcut: str | None = None,
                checkable: bool = False) -> QAction:
        action = QAction(text, self)
        if shortcut:
            action.setShortcut(QKeySequence(shortcut))
            action.setToolTip(f"{text} ({shortcut})")
        action.setCheckable(checkable)
        (action.toggled if checkable else action.triggered).connect(slot)
        self.actions_by_name[name] = action
        self.addAction(action)
        return action

    def _tool_bar(self) -> None:
        bar = QToolBar("Transport")
        bar.setObjectName("transport-bar")
        bar.setMovable(False)
        pb = self.playback
        bar.addAction(self._action("open", "Open…", self._open_dialog, "Ctrl+Shift+O"))
        bar.addAction(self._action("resynthesise", "Resynthesise", self.session.resynthesise, "F5"))
        bar.addSeparator()
        undo, redo = undo_actions(self, self.qdoc)
        self.actions_by_name.update(undo=undo, redo=redo)
        bar.addActions([undo, redo])
        bar.addSeparator()
        bar.addAction(self._action("play", "▶ Play", pb.toggle, "Space"))
        bar.addAction(self._action("play_selection", "▶ Selection", pb.play_selection, "Shift+Space"))
        bar.addAction(self._action("stop", "■ Stop", pb.stop, "Esc"))
        bar.addAction(self._action("loop", "Loop", self._set_loop, "L", checkable=True))
        bar.addSeparator()
        for name in ("zoom_in", "zoom_out", "zoom_selection", "zoom_all", "zoom_back"):
            action = self.keys.actions[name]
            action.setToolTip(f"{action.text()} ({action.shortcut().toString()})")
            bar.addAction(action)
        bar.addSeparator()
        bar.addWidget(self.time_label)
        self.addToolBar(bar)

    def _status_bar(self) -> None:
        self.busy_bar.setRange(0, 0)
        self.busy_bar.setMaximumWidth(140)
        self.busy_bar.setVisible(self.qdoc.document.busy)
        # Shown only for a request that takes a while: Festival's answer to an edit comes
        # in a few tens of ms, and a bar shown and hidden again in that time would only
        # flicker, and lay the status bar out twice while the new face is on its way.
        self.busy_timer = QTimer(self)
        self.busy_timer.setSingleShot(True)
        self.busy_timer.setInterval(BUSY_BAR_AFTER_MS)
        self.busy_timer.timeout.connect(lambda: self.busy_bar.setVisible(self.qdoc.document.busy))
        self.statusBar().addPermanentWidget(self.busy_bar)
        self.times_label = QLabel()
        self.times_label.setToolTip("Whose times the tiers show: in recording mode the "
                                    "coder's, kept as set; in Festival mode those of RUTH's "
                                    "synthesised speech")
        self._show_times(self.qdoc.document.times)
        self.qdoc.times.connect(self._show_times)
        self.statusBar().addPermanentWidget(self.times_label)
        self.statusBar().addPermanentWidget(QLabel(f"viewport: {type(self.viewport).__name__}"))
        self.frames_label = QLabel()
        self.frames_label.setToolTip("During playback: frames of the face shown, and the "
                                     "video frames (1/30 s of the animation) none was shown in")
        self.statusBar().addPermanentWidget(self.frames_label)
        # while playing, what need not follow every frame follows at a few Hz
        self.slow_timer = QTimer(self)
        self.slow_timer.setInterval(SLOW_REFRESH_MS)
        self.slow_timer.timeout.connect(self._slow_refresh)

    def set_footage(self, path: Path | None, offset: float = 0.0) -> None:
        """Show the recording's video beside the viewport (None: none), ``offset`` seconds
        into it at document time 0; it follows the cursor and the playback clock."""
        self.footage.open(path, offset)

    def export_video(self, path: Path, side_by_side: bool | None = None) -> VideoExport | None:
        """Export the animation with its speech to ``path`` (.mp4) with a progress dialog
        that can be cancelled, off the GUI thread; beside the footage when there is footage
        (or as ``side_by_side`` says). The status bar says how it ended."""
        beside = self.footage.path is not None if side_by_side is None else side_by_side
        doc = self.qdoc.document
        driven = doc.driven_schedule()  # by rule or as coded, as the viewport shows it
        loaded = doc.loaded if doc.loaded is None or driven is None else \
            replace(doc.loaded, schedule=driven)
        export = export_document(self, loaded, Path(path),
                                 self.footage.path if beside else None, self.footage.offset)
        if export is not None:
            export.finished.connect(lambda ok, message: self.statusBar().showMessage(message))
        self.video_export = export
        return export

    def _opened(self, _path: object) -> None:
        """The document's own settings: its pitch range, its template (whose language
        recording mode aligns in, unless the settings say otherwise) and the vocabularies
        it chose."""
        self.timeline.set_pitch_range(*pitch_range(self.session.settings))
        doc = self.qdoc.document
        doc.set_template(vocabularies.applied(document_template(self.session.media.template),
                                              doc.tiers, self.session.settings))

    def _follow(self, t: float) -> None:
        if self.playback.playing:
            self.timeline.follow(t)

    def _show_times(self, times: str) -> None:
        self.times_label.setText(f"tiers: {times}")

    def _set_loop(self, on: bool) -> None:
        self.playback.loop = on

    def _open_dialog(self) -> None:
        name, _ = QFileDialog.getOpenFileName(self, "Open markup or schedule", "", FILE_FILTER)
        if name:
            self.session.open(Path(name))

    def _show_playing(self, playing: bool) -> None:
        self.actions_by_name["play"].setText("❚❚ Pause" if playing else "▶ Play")
        self.face_table.set_playing(playing)
        self.timeline.set_playing(playing)
        if playing:
            self.slow_timer.start()
        else:
            self.slow_timer.stop()
        self._slow_refresh()

    def _slow_refresh(self) -> None:
        playing = self.playback.playing
        sampled = getattr(self.viewport, "sampled_face", None)  # spares an evaluation
        doc = self.qdoc.document
        self.face_table.refresh_now(sampled(doc.cursor) if playing and sampled else None)
        stats = getattr(self.viewport, "stats", None)
        if stats is not None and (stats.shown or playing):
            self.frames_label.setText(f"frames: {stats.shown} shown, {stats.dropped} dropped")

    def _show_busy(self, busy: bool) -> None:
        if busy:
            self.busy_timer.start()
        else:
            self.busy_timer.stop()
            self.busy_bar.setVisible(False)

    def _show_time(self, *_: object) -> None:
        doc = self.qdoc.document
        text = f"  cursor {doc.cursor:7.3f} s"
        if doc.selection is not None:
            a, b = doc.selection
            text += f"   selection {a:.3f}–{b:.3f} s ({b - a:.3f} s)"
        self.time_label.setText(text + f"   of {doc.duration:.3f} s")

    def _retitle(self, *_: object) -> None:
        path = self.qdoc.document.path
        self.setWindowTitle(f"{path.name if path else 'untitled'}[*] — RUTH Workbench")

    def dragEnterEvent(self, event: QDragEnterEvent) -> None:
        if dropped_files(event.mimeData()):
            event.acceptProposedAction()

    def dropEvent(self, event: QDropEvent) -> None:
        """A file dropped on the window opens as File ▸ Open would open it (a video
        dropped on the footage pane becomes the footage)."""
        paths = dropped_files(event.mimeData())
        if not paths:
            return
        event.acceptProposedAction()
        footage = self.docks.footage
        on_footage = footage.isVisible() and footage.geometry().contains(event.position().toPoint())
        if on_footage and paths[0].suffix.lower() in VIDEO_SUFFIXES:
            self.set_footage(paths[0], self.footage.offset)
            return
        open_path(self, self.session, paths[0])
        if len(paths) > 1:
            self.statusBar().showMessage(f"Opened {paths[0].name}; the workbench opens one "
                                         f"file at a time ({len(paths) - 1} more dropped)")

    def closeEvent(self, event: QCloseEvent) -> None:
        save_window(self)
        self.playback.stop()
        self.slow_timer.stop()
        self.viewport.release()
        self.footage.player.stop()
        self.timeline.spectrogram.close()
        self.timeline.pitch_tracker.close()
        super().closeEvent(event)
