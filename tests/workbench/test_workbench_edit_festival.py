"""Festival mode with the real Festival: a brow underliner relabelled from 1+2 to 4 with the
keyboard is spoken again in the background, and at the brow peak the face now frowns."""

from __future__ import annotations

import time

import numpy as np
import pytest
from PySide6.QtCore import QPointF, Qt
from PySide6.QtGui import QImage
from PySide6.QtTest import QTest

from workbench.qt.build import Workbench, build_workbench
from workbench_fakes import EXAMPLE, close_workbench

pytestmark = [pytest.mark.festival, pytest.mark.usefixtures("qapp")]


@pytest.fixture
def festival_workbench(qtbot) -> Workbench:  # type: ignore[no-untyped-def]
    wb = build_workbench("kal")
    wb.window.resize(1280, 800)
    wb.window.show()
    qtbot.waitExposed(wb.window)
    yield wb  # type: ignore[misc]
    close_workbench(wb)


def frame(wb: Workbench, qtbot) -> np.ndarray:  # type: ignore[no-untyped-def]
    with qtbot.waitSignal(wb.window.viewport.painted, timeout=5000):
        wb.window.viewport.update()
    image = wb.window.viewport.frame().convertToFormat(QImage.Format.Format_RGB888)
    h, w = image.height(), image.width()
    data = np.frombuffer(image.constBits(), np.uint8, count=image.bytesPerLine() * h)
    return data.reshape(h, image.bytesPerLine())[:, :3 * w].reshape(h, w, 3).copy()


def brow_peak(wb: Workbench) -> float:
    action = next(a for a in wb.document.loaded.schedule.actions if a.channel == "brow")  # type: ignore[union-attr]
    return (action.peak_start + action.peak_end) / 2


def test_changing_the_brow_label_re_synthesises_and_the_face_frowns_at_the_peak(
        festival_workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    wb = festival_workbench
    with qtbot.waitSignal(wb.qdoc.loaded, timeout=60000):
        wb.session.open(EXAMPLE)
    with qtbot.waitActive(wb.window):
        wb.window.activateWindow()
    qtbot.waitUntil(lambda: wb.window.timeline.tiers.vb.width() > 100)
    doc = wb.document
    doc.set_cursor(brow_peak(wb))
    raised, raised_params = frame(wb, qtbot), wb.window.viewport.params
    assert raised_params.brow_inner > 0.5 and raised_params.frown < 0.1
    first = doc.loaded

    tl = wb.window.timeline
    brow = doc.tiers.interval_tier("brow").items[0]  # type: ignore[union-attr]
    row = tl.tier_rows.row_of("brow")
    at = tl.graphics.mapFromScene(tl.tiers.vb.mapViewToScene(
        QPointF((brow.start + brow.end) / 2, row + 0.5)))  # type: ignore[operator]
    QTest.mouseClick(tl.graphics.viewport(), Qt.MouseButton.LeftButton, pos=at)
    QTest.keyClick(tl.graphics, Qt.Key.Key_F2)
    editor = tl.editor.label_editor
    assert editor.isVisible() and editor.popup_values == ["1+2", "4"]
    editor.selectAll()
    QTest.keyClicks(editor, "4")
    start = time.perf_counter()
    with qtbot.waitSignal(wb.qdoc.loaded, timeout=60000):
        QTest.keyClick(editor, Qt.Key.Key_Return)
    took = time.perf_counter() - start
    assert doc.loaded is not first and doc.loaded.markup.words[2].value("brow") == "4"  # type: ignore[union-attr]
    assert [a.label for a in doc.loaded.schedule.actions if a.channel == "brow"] == ["4"]  # type: ignore[union-attr]
    assert doc.tiers.interval_tier("brow").items[0].label == "4"  # type: ignore[union-attr]
    doc.set_cursor(brow_peak(wb))
    frowned, frown_params = frame(wb, qtbot), wb.window.viewport.params
    assert frown_params.frown > 0.5 and frown_params.brow_inner < 0.1
    h = raised.shape[0]
    brows = slice(int(h * 0.15), int(h * 0.45))
    assert np.abs(frowned[brows].astype(int) - raised[brows].astype(int)).mean() > 1.0
    print(f"edit -> new speech on screen: {took * 1000:.0f} ms")

    QTest.keyClick(wb.window, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    # The undo is spoken again in the background (perhaps after the gathering delay).
    qtbot.waitUntil(lambda: [a.label for a in doc.loaded.schedule.actions  # type: ignore[union-attr]
                             if a.channel == "brow"] == ["1+2"], timeout=60000)
