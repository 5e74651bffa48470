"""Praat's and ELAN's keys with the real keyboard and mouse (pytest-qt under Xvfb), the
menus, and the cheat sheet in docs/workbench.md kept equal to the bindings."""

from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest

from test_workbench_edit_qt import interval, open_example, pixel, points
from workbench.qt.build import Workbench
from workbench.qt.keys import KEYS, cheat_sheet

pytestmark = pytest.mark.usefixtures("qapp")
DOCS = Path(__file__).resolve().parents[2] / "docs" / "workbench.md"


def click(wb: Workbench, tier: str, t: float) -> None:
    QTest.mouseClick(wb.window.timeline.graphics.viewport(), Qt.MouseButton.LeftButton,
                     pos=pixel(wb, tier, t))


def key(wb: Workbench, k: Qt.Key, modifiers: Qt.KeyboardModifier = Qt.KeyboardModifier.NoModifier) -> None:
    QTest.keyClick(wb.window.timeline.graphics, k, modifiers)


def test_clicking_an_interval_selects_its_span(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    word = interval(workbench, "words", 4)
    click(workbench, "words", (word.start + word.end) / 2)
    doc = workbench.document
    assert doc.selection == (word.start, word.end) and doc.cursor == word.start
    assert workbench.window.timeline.editor.tier == "words"


def test_a_click_on_nothing_says_so(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    click(workbench, "smile", 1.0)
    assert "Nothing on smile at" in workbench.window.statusBar().currentMessage()
    assert workbench.document.cursor == pytest.approx(1.0, abs=0.01)


def test_arrows_walk_the_chosen_tier_and_choose_tiers(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    first, second = interval(workbench, "words", 0), interval(workbench, "words", 1)
    click(workbench, "words", (first.start + first.end) / 2)
    key(workbench, Qt.Key.Key_Right)
    assert workbench.document.selection == (second.start, second.end)
    key(workbench, Qt.Key.Key_Left)
    assert workbench.document.selection == (first.start, first.end)
    key(workbench, Qt.Key.Key_Down)
    assert workbench.window.timeline.editor.tier == "phones"
    key(workbench, Qt.Key.Key_Up)
    assert workbench.window.timeline.editor.tier == "words"


def test_a_point_is_easy_to_hit_when_zoomed_in(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    """A click 9 ms from a point, zoomed in to 0.5 s across the window, takes the point."""
    open_example(workbench, qtbot)
    nod = points(workbench, "jog_batons")[0]
    workbench.window.timeline.wave.setXRange(nod.time - 0.25, nod.time + 0.25, padding=0)
    qtbot.wait(50)
    click(workbench, "jog_batons", nod.time + 0.009)
    editor = workbench.window.timeline.editor
    assert editor.tier == "jog_batons" and editor.index == 0
    key(workbench, Qt.Key.Key_Delete)
    assert points(workbench, "jog_batons")[0] != nod


def test_enter_splits_the_interval_at_the_cursor_and_asks_the_new_label(
        workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    word = interval(workbench, "words", 4)  # "similar"
    click(workbench, "words", (word.start + word.end) / 2)
    middle = round((word.start + word.end) / 2, 3)
    workbench.document.set_cursor(middle)
    key(workbench, Qt.Key.Key_Return)
    editor = workbench.window.timeline.editor.label_editor
    assert editor.isVisible()
    QTest.keyClicks(editor, "lar")
    QTest.keyClick(editor, Qt.Key.Key_Return)
    left, right = interval(workbench, "words", 4), interval(workbench, "words", 5)
    assert (left.start, left.end, left.label) == (word.start, middle, word.label)
    assert (right.start, right.end, right.label) == (middle, word.end, "lar")


def test_enter_on_a_point_tier_adds_a_point_at_the_cursor(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    click(workbench, "blinks", 0.6)
    workbench.document.set_cursor(0.6)
    key(workbench, Qt.Key.Key_Return)
    editor = workbench.window.timeline.editor.label_editor
    QTest.keyClicks(editor, "blink")
    QTest.keyClick(editor, Qt.Key.Key_Return)
    assert [(p.time, p.label) for p in points(workbench, "blinks")] == [(0.6, "blink")]


def test_label_hotkeys_take_the_tiers_vocabulary(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    brow = interval(workbench, "brow", 0)
    click(workbench, "brow", (brow.start + brow.end) / 2)
    values = workbench.document.template.vocabularies()["brow"].values
    key(workbench, Qt.Key.Key_2)
    assert interval(workbench, "brow", 0).label == values[1]
    key(workbench, Qt.Key.Key_9)
    assert "has no vocabulary entry 9" in workbench.window.statusBar().currentMessage()
    QTest.keyClick(workbench.window.timeline.graphics, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert interval(workbench, "brow", 0).label == brow.label


def test_praats_zoom_keys_and_back(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    tl, ctrl = workbench.window.timeline, Qt.KeyboardModifier.ControlModifier
    whole = tl.visible_range()
    workbench.document.set_cursor(2.0)
    key(workbench, Qt.Key.Key_I, ctrl)
    zoomed = tl.visible_range()
    assert zoomed[1] - zoomed[0] == pytest.approx((whole[1] - whole[0]) / 2)
    key(workbench, Qt.Key.Key_O, ctrl)
    assert tl.visible_range() == pytest.approx(whole)
    workbench.document.set_selection((1.0, 1.5))
    key(workbench, Qt.Key.Key_N, ctrl)
    assert tl.visible_range() == pytest.approx((1.0, 1.5))
    key(workbench, Qt.Key.Key_B, ctrl)
    assert tl.visible_range() == pytest.approx(whole)
    key(workbench, Qt.Key.Key_N, ctrl)
    key(workbench, Qt.Key.Key_A, ctrl)
    assert tl.visible_range() == pytest.approx((0.0, workbench.document.duration))


def test_tab_plays_the_selection_and_stops(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    playback = workbench.playback
    workbench.document.set_selection((1.0, 3.0))
    key(workbench, Qt.Key.Key_Tab)
    assert playback.playing and playback.clock.now() >= 1.0
    key(workbench, Qt.Key.Key_Tab)
    assert not playback.playing
    QTest.keyClick(workbench.window.timeline.graphics, Qt.Key.Key_Space, Qt.KeyboardModifier.ControlModifier)
    assert playback.playing  # ELAN's play/pause
    QTest.keyClick(workbench.window.timeline.graphics, Qt.Key.Key_Space, Qt.KeyboardModifier.ControlModifier)
    assert not playback.playing


def test_playback_scrolls_a_zoomed_view(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    tl = workbench.window.timeline
    tl.wave.setXRange(0.0, 0.5, padding=0)
    workbench.document.set_cursor(0.1)
    workbench.playback.play()
    qtbot.waitUntil(lambda: tl.visible_range()[0] >= 0.49, timeout=5000)
    workbench.playback.stop()
    lo, hi = tl.visible_range()
    assert hi - lo == pytest.approx(0.5)  # paged on, not zoomed out


def test_copy_and_paste_an_annotation(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    nod = points(workbench, "jog_batons")[0]
    click(workbench, "jog_batons", nod.time)
    ctrl = Qt.KeyboardModifier.ControlModifier
    key(workbench, Qt.Key.Key_C, ctrl)
    workbench.document.set_cursor(3.5)
    key(workbench, Qt.Key.Key_V, ctrl)
    assert (3.5, nod.label) in [(p.time, p.label) for p in points(workbench, "jog_batons")]


def test_every_action_is_in_a_menu(workbench: Workbench) -> None:
    menus = [a.text() for a in workbench.window.menuBar().actions()]
    assert menus[-6:] == ["&Edit", "&View", "&Tier", "F&ace", "&Play", "&Help"]  # File first
    listed = {a for m in workbench.window.menus.values() for a in _all(m)}
    for binding in KEYS:
        assert workbench.window.actions_by_name[binding.name] in listed, binding.name


def _all(menu):  # type: ignore[no-untyped-def]
    for action in menu.actions():
        yield action
        if action.menu() is not None:
            yield from _all(action.menu())


def test_the_cheat_sheet_in_the_docs_is_the_bindings() -> None:
    text = DOCS.read_text("utf-8")
    for keys, what in cheat_sheet():
        assert f"| {keys} | {what} |" in text, keys


def test_shift_tab_plays_what_the_window_shows(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    tl = workbench.window.timeline
    tl.wave.setXRange(2.0, 3.0, padding=0)
    workbench.document.set_cursor(0.5)  # outside the window: Shift+Tab plays the window anyway
    key(workbench, Qt.Key.Key_Backtab, Qt.KeyboardModifier.ShiftModifier)
    assert workbench.playback.playing
    assert 2.0 - 1e-6 <= workbench.playback.clock.now() <= 3.0
    workbench.playback.stop()


def test_cut_takes_the_annotation_away_and_paste_puts_it_back(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    nod = points(workbench, "jog_batons")[1]
    click(workbench, "jog_batons", nod.time)
    ctrl = Qt.KeyboardModifier.ControlModifier
    key(workbench, Qt.Key.Key_X, ctrl)
    assert nod not in points(workbench, "jog_batons")
    workbench.document.set_cursor(nod.time)
    key(workbench, Qt.Key.Key_V, ctrl)
    assert nod in points(workbench, "jog_batons")


def test_find_and_find_next_walk_the_labels(workbench: Workbench, qtbot, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    monkeypatch.setattr("workbench.qt.keys.QInputDialog.getText", lambda *a, **k: ("L+H", True))
    key(workbench, Qt.Key.Key_F, Qt.KeyboardModifier.ControlModifier)
    editor, doc = workbench.window.timeline.editor, workbench.document
    first = (editor.tier, editor.index, doc.cursor)
    assert editor.tier == "tones" and "L+H" in editor.chosen_item().label
    key(workbench, Qt.Key.Key_F3)
    assert doc.cursor > first[2] and "L+H" in editor.chosen_item().label
    assert "Found 'L+H'" in workbench.window.statusBar().currentMessage()


def test_a_right_click_on_an_annotation_offers_its_commands(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    brow = interval(workbench, "brow", 0)
    tl = workbench.window.timeline
    QTest.mouseClick(tl.graphics.viewport(), Qt.MouseButton.RightButton,
                     pos=pixel(workbench, "brow", (brow.start + brow.end) / 2))
    menu = workbench.window.tier_menu.context
    assert menu is not None
    qtbot.waitUntil(menu.isVisible)
    texts = [a.text() for a in menu.actions()]
    assert "Edit label" in texts and "Delete annotation" in texts and "Copy annotation" in texts
    labels = next(a.menu() for a in menu.actions() if a.menu() is not None)
    assert [a.text().split("\t")[0] for a in labels.actions()][:2] == list(
        workbench.document.template.vocabularies()["brow"].values[:2])
    delete = next(a for a in menu.actions() if a.text() == "Delete annotation")
    QTest.mouseClick(menu, Qt.MouseButton.LeftButton, pos=menu.actionGeometry(delete).center())
    assert workbench.document.tiers.interval_tier("brow").items == ()
