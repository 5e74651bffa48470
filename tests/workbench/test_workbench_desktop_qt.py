"""The workbench as a desktop application: docks that move, detach and come back, the
window's arrangement and the recent files remembered (QSettings), files dropped on it."""

from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtCore import QMimeData, QPointF, Qt, QUrl
from PySide6.QtGui import QDragEnterEvent, QDragMoveEvent, QDropEvent
from PySide6.QtWidgets import QApplication

from workbench.qt.build import Workbench
from workbench.qt.layout import MIN_FACE_WIDTH, arrange
from workbench.qt.menus import FileActions
from workbench.qt.settings import (add_recent, last_folder, recent_files, remember_folder,
                                   restore_window, save_window, settings)
from workbench_fakes import EXAMPLE

pytestmark = pytest.mark.usefixtures("qapp")
RIGHT = Qt.DockWidgetArea.RightDockWidgetArea


def test_face_and_footage_each_get_320_px_at_1440x900(workbench: Workbench, qtbot, tmp_path) -> None:  # type: ignore[no-untyped-def]
    window = workbench.window
    window.resize(1440, 900)
    with qtbot.waitSignal(workbench.qdoc.loaded, timeout=10000):
        workbench.session.open(EXAMPLE)
    from test_workbench_footage import make_counter_video  # a small real video

    video = make_counter_video(tmp_path / "counter.mp4")
    window.set_footage(video, 0.0)
    qtbot.waitUntil(lambda: window.docks.footage.isVisible(), timeout=5000)
    qtbot.wait(100)
    face, footage = window.docks.face, window.docks.footage
    assert face.width() >= MIN_FACE_WIDTH and footage.width() >= MIN_FACE_WIDTH
    assert abs(face.y() - footage.y()) < 5  # side by side
    arrange(window, window.docks, side_by_side=False)
    qtbot.wait(100)
    assert footage.y() > face.y() + face.height() - 5  # the face above the footage
    assert face.width() >= MIN_FACE_WIDTH


def test_the_face_detaches_into_a_window_of_its_own_and_still_draws(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    with qtbot.waitSignal(workbench.qdoc.loaded, timeout=10000):
        workbench.session.open(EXAMPLE)
    face = workbench.window.docks.face
    face.setFloating(True)
    qtbot.waitUntil(lambda: face.isFloating() and face.isVisible(), timeout=5000)
    viewport = workbench.window.viewport
    with qtbot.waitSignal(viewport.painted, timeout=5000):
        workbench.document.set_cursor(1.9)
    assert viewport.frame().width() > 100
    face.setFloating(False)
    qtbot.waitUntil(lambda: not face.isFloating(), timeout=5000)
    with qtbot.waitSignal(viewport.painted, timeout=5000):
        workbench.document.set_cursor(1.0)


def test_the_arrangement_is_remembered(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    window = workbench.window
    window.resize(1300, 850)
    window.removeDockWidget(window.docks.markup)
    window.addDockWidget(Qt.DockWidgetArea.LeftDockWidgetArea, window.docks.markup)
    window.docks.markup.show()
    qtbot.wait(50)
    save_window(window)
    arrange(window, window.docks, side_by_side=True)
    assert window.dockWidgetArea(window.docks.markup) == RIGHT
    assert restore_window(window)
    assert window.dockWidgetArea(window.docks.markup) == Qt.DockWidgetArea.LeftDockWidgetArea


def test_recent_files_and_last_folders(tmp_path: Path) -> None:
    settings().clear()
    files = []
    for k in range(12):
        f = tmp_path / f"take{k}.ruth"
        f.write_text("(hello)\n")
        files.append(f)
        add_recent(f)
    add_recent(files[3])
    listed = recent_files()
    assert listed[0] == files[3].resolve() and len(listed) == 10 and len(set(listed)) == 10
    remember_folder("open", tmp_path / "take1.ruth")
    assert last_folder("open") == str(tmp_path)
    assert last_folder("footage") == str(Path.home())


def test_opening_a_file_puts_it_in_open_recent(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    settings().clear()
    actions = FileActions(workbench.window, workbench.session, workbench.qdoc)
    try:
        with qtbot.waitSignal(workbench.qdoc.loaded, timeout=10000):
            workbench.session.open(EXAMPLE)
        assert recent_files()[0] == EXAMPLE.resolve()
        actions.recent.refill()
        names = [a.text() for a in actions.recent.menu.actions()]
        assert names[0] == f"&1 {EXAMPLE.name}"
    finally:
        actions.close()


def test_a_file_dropped_on_the_window_opens(workbench: Workbench, qtbot, tmp_path) -> None:  # type: ignore[no-untyped-def]
    markup = tmp_path / "dropped.ruth"
    markup.write_text(EXAMPLE.read_text("utf-8"), "utf-8")
    data = QMimeData()
    data.setUrls([QUrl.fromLocalFile(str(markup))])
    window = workbench.window
    at = window.timeline.geometry().center()  # over the timeline
    copy, left, none = (Qt.DropAction.CopyAction, Qt.MouseButton.LeftButton,
                        Qt.KeyboardModifier.NoModifier)
    enter = QDragEnterEvent(QPointF(at), copy, data, left, none)
    assert QApplication.sendEvent(window, enter) and enter.isAccepted()
    QApplication.sendEvent(window, QDragMoveEvent(QPointF(at), copy, data, left, none))
    with qtbot.waitSignal(workbench.qdoc.loaded, timeout=10000):
        QApplication.sendEvent(window, QDropEvent(QPointF(at), copy, data, left, none))
    assert workbench.document.path == markup
    text = QMimeData()
    text.setText("not a file")
    refused = QDragEnterEvent(QPointF(at), copy, text, left, none)
    QApplication.sendEvent(window, refused)
    assert not refused.isAccepted()  # only files are taken
