"""workbench.qt.facefirst.AfterFace after its window went: the document outlives the window,
and its signals can still reach the AfterFace whose timer was deleted with the window."""

from __future__ import annotations

import shiboken6
from PySide6.QtCore import QObject

from workbench.qt.facefirst import AfterFace


class _Viewport(QObject):
    face_on_its_way = True


def test_work_asked_for_after_the_window_went_is_dropped_not_an_error(qtbot) -> None:  # type: ignore[no-untyped-def]
    window = QObject()
    done: list[str] = []
    after = AfterFace(_Viewport(), window)
    after.call("rows", lambda: done.append("held"))
    assert after.waiting
    shiboken6.delete(window)  # the window closed: this AfterFace and its timer with it
    after.busy_changed(False)
    after.run_pending()
    after.call("rows", lambda: done.append("late"), wait=False)
    assert done == []
    assert not after.waiting


def test_work_waits_for_the_face_and_runs_when_asked(qtbot) -> None:  # type: ignore[no-untyped-def]
    window = QObject()
    done: list[str] = []
    after = AfterFace(_Viewport(), window)
    after.call("rows", lambda: done.append("first"))
    after.call("rows", lambda: done.append("second"))  # replaces the first
    assert done == []
    after.run_pending()
    assert done == ["second"]
