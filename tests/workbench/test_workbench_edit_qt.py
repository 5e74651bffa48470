"""Editing in the window with the real mouse and keyboard (pytest-qt under Xvfb): relabel
through the vocabulary popup, add, delete, drag a shared boundary, undo and redo with the
keys; problems outlined on their tier and listed in the dock; Festival mode's requests
after edits, and stale results dropped."""

from __future__ import annotations

import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtTest import QTest

from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier
from workbench.edits import Relabel
from workbench.qt.build import Workbench
from workbench_fakes import EXAMPLE, FakeSynthesiser

pytestmark = pytest.mark.usefixtures("qapp")


def open_example(wb: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    with qtbot.waitSignal(wb.qdoc.loaded, timeout=10000):
        wb.session.open(EXAMPLE)
    qtbot.waitUntil(lambda: wb.window.timeline.tiers.vb.width() > 100)
    with qtbot.waitActive(wb.window):  # keys go to the focused widget of the active window
        wb.window.activateWindow()


def pixel(wb: Workbench, tier: str, t: float, y: float = 0.5) -> QPoint:
    """Where time ``t`` of tier ``tier``'s row is in the tiers' graphics view."""
    tl = wb.window.timeline
    row = tl.tier_rows.row_of(tier)
    assert row is not None
    scene = tl.tiers.vb.mapViewToScene(QPointF(t, row + y))
    return tl.graphics.mapFromScene(scene)


def interval(wb: Workbench, tier: str, index: int = 0) -> Interval:
    found = wb.document.tiers.interval_tier(tier)  # type: ignore[union-attr]
    assert isinstance(found, IntervalTier)
    return found.items[index]


def points(wb: Workbench, tier: str) -> tuple[Point, ...]:
    found = wb.document.tiers.point_tier(tier)  # type: ignore[union-attr]
    assert isinstance(found, PointTier)
    return found.items


def double_click(wb: Workbench, at: QPoint) -> None:
    """What a double click delivers: press, release, double-click, release (QTest's
    mouseDClick sends the double-click event alone)."""
    view, left = wb.window.timeline.graphics.viewport(), Qt.MouseButton.LeftButton
    QTest.mouseClick(view, left, pos=at)
    QTest.mouseDClick(view, left, pos=at)
    QTest.mouseRelease(view, left, pos=at)


def test_relabel_a_brow_through_the_vocabulary_popup_then_undo_and_redo_with_the_keys(
        workbench: Workbench, fake_synth: FakeSynthesiser, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    brow = interval(workbench, "brow")
    double_click(workbench, pixel(workbench, "brow", (brow.start + brow.end) / 2))
    editor = workbench.window.timeline.editor.label_editor
    qtbot.waitUntil(editor.isVisible)
    assert editor.popup_values == ["1+2", "4"] and editor.text() == "1+2"
    assert editor.completer_.popup().isVisible()
    calls = fake_synth.calls
    with qtbot.waitSignal(workbench.qdoc.loaded, timeout=10000):
        QTest.keyClicks(editor, "4")
        QTest.keyClick(editor, Qt.Key.Key_Return)
    assert not editor.isVisible()
    assert fake_synth.calls == calls + 1  # Festival mode: spoken again
    assert interval(workbench, "brow").label == "4"
    assert '(brow "4")' in workbench.window.markup_text.toPlainText()
    assert workbench.window.actions_by_name["undo"].isEnabled()
    window = workbench.window
    QTest.keyClick(window, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert interval(workbench, "brow").label == "1+2"
    assert '(brow "1+2")' in window.markup_text.toPlainText()
    QTest.keyClick(window, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier
                   | Qt.KeyboardModifier.ShiftModifier)
    assert interval(workbench, "brow").label == "4"
    qtbot.waitUntil(lambda: not workbench.document.busy, timeout=10000)


def drag(wb: Workbench, qtbot, a: QPoint, b: QPoint,  # type: ignore[no-untyped-def]
         modifier: Qt.KeyboardModifier = Qt.KeyboardModifier.NoModifier) -> None:
    """Press, move in steps (pyqtgraph takes at most 100 moves a second), release."""
    view = wb.window.timeline.graphics.viewport()
    QTest.mousePress(view, Qt.MouseButton.LeftButton, modifier, pos=a)
    for k in range(1, 9):
        qtbot.wait(15)
        QTest.mouseMove(view, a + (b - a) * (k / 8))
    QTest.mouseRelease(view, Qt.MouseButton.LeftButton, modifier, pos=b)


def test_drag_a_shared_word_boundary_and_undo(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    far, greater = interval(workbench, "words", 0), interval(workbench, "words", 1)
    assert far.end == greater.start
    drag(workbench, qtbot, pixel(workbench, "words", far.end),
         pixel(workbench, "words", far.end + 0.15))
    far2, greater2 = interval(workbench, "words", 0), interval(workbench, "words", 1)
    assert far2.end == greater2.start == pytest.approx(far.end + 0.15, abs=0.01)
    assert workbench.document.selection is None  # a boundary drag selects nothing
    workbench.window.actions_by_name["undo"].trigger()
    assert interval(workbench, "words", 0) == far and interval(workbench, "words", 1) == greater


def test_click_a_baton_and_delete_it_with_the_key(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    nod = points(workbench, "jog_batons")[0]
    assert nod.label == "D*"
    graphics = workbench.window.timeline.graphics
    QTest.mouseClick(graphics.viewport(), Qt.MouseButton.LeftButton,
                     pos=pixel(workbench, "jog_batons", nod.time + 0.004))
    editor = workbench.window.timeline.editor
    assert (editor.tier, editor.index) == ("jog_batons", 0)
    with qtbot.waitSignal(workbench.qdoc.loaded, timeout=10000):
        QTest.keyClick(graphics, Qt.Key.Key_Delete)
    assert [p.label for p in points(workbench, "jog_batons")] == ["U*"]
    assert workbench.document.markup.words[4].get("jog") is None  # type: ignore[union-attr]


def test_double_click_an_empty_place_adds_a_blink(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    ever = interval(workbench, "words", 6)
    t = (ever.start + ever.end) / 2
    double_click(workbench, pixel(workbench, "blinks", t))
    editor = workbench.window.timeline.editor.label_editor
    qtbot.waitUntil(editor.isVisible)
    assert editor.popup_values == ["blink"]
    with qtbot.waitSignal(workbench.qdoc.loaded, timeout=10000):
        QTest.keyClicks(editor, "blink")
        QTest.keyClick(editor, Qt.Key.Key_Return)
    [blink] = points(workbench, "blinks")
    assert ever.start < blink.time <= ever.end  # retimed by the speech, on the same word
    assert workbench.document.markup.words[6].has("blink")  # type: ignore[union-attr]


def test_a_problem_is_outlined_on_its_tier_and_listed_without_blocking(
        workbench: Workbench, fake_synth: FakeSynthesiser, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    shown, calls = workbench.document.loaded, fake_synth.calls
    brow = interval(workbench, "brow")
    double_click(workbench, pixel(workbench, "brow", (brow.start + brow.end) / 2))
    editor = workbench.window.timeline.editor.label_editor
    qtbot.waitUntil(editor.isVisible)
    editor.selectAll()
    QTest.keyClicks(editor, "9")
    QTest.keyClick(editor, Qt.Key.Key_Return)
    assert interval(workbench, "brow").label == "9"  # allowed, but flagged
    rows = workbench.window.timeline.tier_rows
    [(tier, box)] = rows.problem_boxes
    assert tier == "brow" and "'9' is not in the brow vocabulary" in box.toolTip()
    row = rows.row_of("brow")
    assert box.rect().top() > row and box.rect().bottom() < row + 1  # type: ignore[operator]
    scene_pos = workbench.window.timeline.graphics.mapToScene(
        pixel(workbench, "brow", (brow.start + brow.end) / 2))
    assert box in workbench.window.timeline.graphics.scene().items(scene_pos)
    listed = workbench.window.problem_list
    assert listed.count() == 1 and listed.item(0).text().startswith("brow at ")
    assert workbench.window.problem_dock.windowTitle() == "Problems (1)"
    assert fake_synth.calls == calls and workbench.document.loaded is shown  # last good speech
    assert "the last good speech stays" in workbench.window.statusBar().currentMessage()
    QTest.keyClick(workbench.window, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert rows.problem_boxes == [] and listed.item(0).text().startswith("No problems")


def test_while_speech_is_made_edits_make_it_stale_and_only_the_newest_is_shown(
        workbench: Workbench, fake_synth: FakeSynthesiser, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    doc = workbench.document
    shown = doc.loaded
    dropped: list[int] = []
    accept = doc.accept

    def spy(reply):  # type: ignore[no-untyped-def]
        taken = accept(reply)
        if not taken:
            dropped.append(reply.request_id)
        return taken
    doc.accept = spy  # type: ignore[method-assign]
    fake_synth.hold()
    doc.edit(Relabel("brow", 0, "4"))
    assert fake_synth.started.acquire(timeout=10)  # the first edit is spoken at once
    first = doc.latest_request
    doc.edit(Relabel("jog", 0, "D"))  # within the throttle: gathered, asked for after it
    assert doc.loaded is shown
    with qtbot.waitSignal(workbench.window.speech_after_edits.requested, timeout=5000):
        pass
    assert doc.loaded is shown  # the previous result stays until the new one is ready
    with qtbot.waitSignal(workbench.qdoc.loaded, timeout=10000) as blocker:
        fake_synth.release()
    qtbot.waitUntil(lambda: not doc.busy, timeout=10000)
    assert first is not None and dropped == [first]
    spoken = blocker.args[0].markup
    assert spoken.words[2].value("brow") == "4" and spoken.words[0].value("jog") == "D"
    assert interval(workbench, "brow").label == "4" and interval(workbench, "jog").label == "D"


def test_a_relabel_redraws_its_own_row_only(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    rows = workbench.window.timeline.tier_rows
    words, brow = rows.row_of("words"), rows.row_of("brow")
    assert words is not None and brow is not None
    words_items = list(rows._rows[words])
    with qtbot.waitSignal(workbench.qdoc.loaded, timeout=10000):
        assert workbench.document.edit(Relabel("brow", 0, "4"))
    assert rows._rows[words] == words_items  # the same items: the words row was not redrawn

    def shown() -> list[str]:
        return [t.textItem.toPlainText() for t in rows._texts[brow] if t.isVisible()]
    # the row is laid out just after the new face is painted (workbench.qt.facefirst)
    qtbot.waitUntil(lambda: shown() == ["4"], timeout=5000)
    assert rows._rows[words] == words_items
    assert any(a.label == "4" for a in workbench.document.loaded.schedule.actions)  # type: ignore[union-attr]


def test_in_recording_mode_every_edit_asks_at_once(qtbot) -> None:  # type: ignore[no-untyped-def]
    from ruth_engine.markup.model import Markup, Word
    from workbench.document import Document
    from workbench.qt.model import QtDocument, SpeechAfterEdits

    for at_once, expected in ((False, 1), (True, 3)):
        document = Document()
        asked: list[int] = []
        gather = SpeechAfterEdits(QtDocument(document), lambda: asked.append(1),
                                  at_once=lambda: at_once)
        for _ in range(3):
            document.markup_edited.emit(Markup((Word("far"),)))
        assert len(asked) == expected  # gathered: the later two wait for the throttle
        gather.timer.stop()
