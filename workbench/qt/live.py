"""``ruth-workbench --live`` (what ``ruth live`` hands over to): a live RUTH in a window.

The pipeline is the engine's (``ruth_engine.live``: command queue, loader, display thread,
sound thread and clock); this window only adds views, never logic: a full-size viewport
that draws the display thread's latest frame, a command line at the bottom that is one
more client of the same queue (Esc interrupts), and a status bar with the sound backend
and the last event. Commands also come on stdin and from ``--listen`` / ``--socket``, as
for ``ruth live --headless``.
"""

from __future__ import annotations

import argparse
import sys
import threading
from collections.abc import Sequence
from pathlib import Path

import moderngl
from PySide6.QtCore import QEvent, QObject, Qt, QTimer, Signal
from PySide6.QtGui import QKeyEvent
from PySide6.QtOpenGLWidgets import QOpenGLWidget
from PySide6.QtWidgets import QApplication, QLabel, QLineEdit, QMainWindow, QVBoxLayout, QWidget

from ruth_engine.face.params import FaceParams
from ruth_engine.live.cli import (add_live_arguments, add_window_arguments, check_listen_args,
                                  log, start_serving)
from ruth_engine.live.engine import LiveRuth
from ruth_engine.live.events import LiveEvent
from ruth_engine.live.server import ListenError
from ruth_engine.live.transport import Transport
from ruth_engine.render.renderer import HeadRenderer

REFRESH_MS = 16  # the window redraws from the display thread's latest frame this often


class LiveViewport(QOpenGLWidget):
    """The engine's HeadRenderer drawing whatever face it is given."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.params = FaceParams()
        self.frames_painted = 0
        self._ctx: moderngl.Context | None = None
        self._renderer: HeadRenderer | None = None
        self.setMinimumSize(320, 240)

    def initializeGL(self) -> None:
        self._ctx = moderngl.create_context()
        self._renderer = HeadRenderer(self._ctx)

    def paintGL(self) -> None:
        assert self._ctx is not None and self._renderer is not None
        self._renderer.draw(self._ctx.detect_framebuffer(), self.params)
        self.frames_painted += 1


class _Events(QObject):
    """Replies to the window's own commands, carried to the GUI thread."""

    happened = Signal(object)


class LiveWindow(QMainWindow):
    def __init__(self, live: LiveRuth) -> None:
        super().__init__()
        self.live = live
        self.setWindowTitle("RUTH live")
        self.viewport = LiveViewport()
        self.command_line = QLineEdit()
        self.command_line.setPlaceholderText("a command, e.g. say Hello there.  (Esc: interrupt)")
        self.command_line.returnPressed.connect(self._submit)
        body = QWidget()
        layout = QVBoxLayout(body)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.viewport, 1)
        layout.addWidget(self.command_line)
        self.setCentralWidget(body)
        sound = live.transport
        self.statusBar().addPermanentWidget(QLabel(
            f"sound: {sound.backend} ({sound.detail})" if sound.sound is not None
            else "sound: none (system clock)"))
        self.last_event = QLabel("ready")
        self.state = QLabel("at rest")
        self.statusBar().addWidget(self.state)
        self.statusBar().addWidget(self.last_event, 1)
        self._events = _Events()
        self._events.happened.connect(self._show_event)
        self.command_line.installEventFilter(self)  # Esc there interrupts too
        self._seen = -1
        self._timer = QTimer(self)
        self._timer.setInterval(REFRESH_MS)
        self._timer.timeout.connect(self._refresh)
        self._timer.start()

    def keyPressEvent(self, event: QKeyEvent) -> None:
        if event.key() == Qt.Key.Key_Escape:
            self._interrupt()
        else:
            super().keyPressEvent(event)

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        if (event.type() == QEvent.Type.KeyPress and isinstance(event, QKeyEvent)
                and event.key() == Qt.Key.Key_Escape):
            self._interrupt()
            return True
        return super().eventFilter(watched, event)

    def _refresh(self) -> None:
        frame = self.live.latest_frame()
        if frame.index != self._seen:
            self._seen = frame.index
            self.viewport.params = frame.params
            self.viewport.update()
            self.state.setText(f"request {frame.request_id} at {frame.t:.2f} s"
                               if frame.request_id else "at rest")

    def submit(self, line: str) -> int:
        return self.live.submit(line, self._events.happened.emit)

    def _submit(self) -> None:
        line = self.command_line.text().strip()
        if line:
            self.submit(line)
            self.command_line.clear()

    def _interrupt(self) -> None:
        self.submit("interrupt")

    def _show_event(self, event: object) -> None:
        assert isinstance(event, LiveEvent)
        text = f"{event.request_id} {event.command}: {event.event} at {event.t:.2f} s"
        message = event.get("message")
        self.last_event.setText(text + (f" - {message}" if message else ""))


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="ruth-workbench --live",
                                description="A live RUTH in a window (docs/live.md).")
    add_live_arguments(p)
    add_window_arguments(p)
    return p


def main(argv: Sequence[str]) -> int:
    args = build_parser().parse_args(list(argv))
    try:
        stay = check_listen_args(args)
    except ListenError as exc:
        log(f"ruth live: error: {exc}")
        return 2
    from workbench.app import NO_DISPLAY, has_display
    from workbench.qt.viewport import request_gl_format

    if not has_display():
        print(NO_DISPLAY.replace("ruth-workbench", "ruth-workbench --live"), file=sys.stderr)
        return 2
    request_gl_format()
    app = QApplication.instance() or QApplication(sys.argv[:1])
    live = LiveRuth(voice=args.voice, transport=Transport.open(sound=not args.no_sound),
                    max_queue=args.max_queue, log=log)
    served = start_serving(live, args)
    if served is None:
        return 2
    listeners, ended = served
    window = LiveWindow(live)
    width, height = (int(v) for v in args.size.lower().split("x"))
    window.resize(width, height)
    window.show()
    shot_pending = [args.screenshot is not None]  # never end before the screenshot is taken
    watch = QTimer(window)
    watch.timeout.connect(lambda: None if shot_pending[0] else _maybe_quit(live, ended, stay))
    watch.start(50)
    if args.screenshot is not None:
        def take() -> None:
            _screenshot(window, args.screenshot)
            shot_pending[0] = False
        QTimer.singleShot(round(args.screenshot_at * 1000), take)
    try:
        app.exec()
    finally:
        for listener in listeners:
            listener.close()
        live.close()
    return 0


def _maybe_quit(live: LiveRuth, ended: threading.Event, stay: bool) -> None:
    if live.quit_requested.is_set() or (ended.is_set() and not stay and live.idle.is_set()):
        QApplication.quit()


def _screenshot(window: LiveWindow, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    window.grab().save(str(path))
    log(f"ruth live: screenshot {path} (frame {window.live.latest_frame().index}, "
        f"{window.viewport.frames_painted} painted)")
