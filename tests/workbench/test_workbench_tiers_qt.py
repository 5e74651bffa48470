"""Tier management (issue 8, item 8) in the window: add, rename, delete and reorder tiers,
interval or point, from the Tier menu and from a right click on a tier row, each undoable,
kept in the .ruthwb and in the exports."""

from __future__ import annotations

import pytest
from PySide6.QtCore import QPointF, Qt
from PySide6.QtTest import QTest

from ruth_engine.tiers.model import IntervalTier, PointTier
from ruth_engine.tiers.textgrid import load_textgrid
from workbench.docfile import load_document
from workbench.qt.menus import FileActions
from workbench_fakes import EXAMPLE


@pytest.fixture
def bench(workbench, qtbot):  # type: ignore[no-untyped-def]
    actions = FileActions(workbench.window, workbench.session, workbench.qdoc)
    with qtbot.waitSignal(workbench.qdoc.busy, check_params_cb=lambda b: not b, timeout=10000):
        workbench.session.open(EXAMPLE)
    qtbot.waitUntil(lambda: workbench.window.timeline.tiers.vb.width() > 100)
    answers: list[tuple[str, bool]] = []
    workbench.window.tier_menu.ask = lambda *_a: answers.pop(0)
    yield workbench, actions, answers
    actions.close()


def right_click_row(wb, tier: str) -> None:  # type: ignore[no-untyped-def]
    tl = wb.window.timeline
    row = tl.tier_rows.row_of(tier)
    t = 0.5 * wb.document.duration
    at = tl.graphics.mapFromScene(tl.tiers.vb.mapViewToScene(QPointF(t, row + 0.5)))
    QTest.mouseClick(tl.graphics.viewport(), Qt.MouseButton.RightButton, pos=at)


def click_menu_item(qtbot, menu, text_start: str) -> None:  # type: ignore[no-untyped-def]
    qtbot.waitUntil(menu.isVisible)
    action = next(a for a in menu.actions() if a.text().startswith(text_start))
    QTest.mouseClick(menu, Qt.MouseButton.LeftButton, pos=menu.actionGeometry(action).center())


def test_the_context_menu_renames_a_tier_and_ctrl_z_undoes_it(bench, qtbot) -> None:  # type: ignore[no-untyped-def]
    wb, actions, answers = bench
    doc = wb.document
    before = doc.tiers
    right_click_row(wb, "jog")
    menu = wb.window.tier_menu.context
    assert menu is not None and wb.window.tier_menu.chosen == "jog"
    answers.append(("head_jog_coderB", True))
    click_menu_item(qtbot, menu, "Rename tier 'jog'")
    assert "head_jog_coderB" in doc.tiers.names and "jog" not in doc.tiers.names
    assert doc.tiers.get("head_jog_coderB").items == before.get("jog").items
    assert "head_jog_coderB" in wb.window.timeline.tier_rows.names  # its row, renamed
    with qtbot.waitActive(wb.window):
        wb.window.activateWindow()
    QTest.keyClick(wb.window, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert doc.tiers == before


def test_add_move_delete_from_the_tier_menu_saved_and_exported(bench, qtbot, tmp_path) -> None:  # type: ignore[no-untyped-def]
    wb, actions, answers = bench
    doc, menu = wb.document, wb.window.tier_menu
    wb.window.timeline.editor.choose("brow", None)
    answers += [("gaze", True), ("gesture", True)]
    assert menu.run("add_point") and menu.run("add_interval")
    names = doc.tiers.names
    assert names[names.index("brow") + 1:names.index("brow") + 3] == ("gaze", "gesture")
    assert isinstance(doc.tiers.get("gaze"), PointTier)
    assert isinstance(doc.tiers.get("gesture"), IntervalTier)
    wb.window.timeline.editor.choose("gesture", None)
    k = doc.tiers.names.index("gesture")
    assert menu.run("up") and doc.tiers.names.index("gesture") == k - 1
    wb.window.timeline.editor.choose("smile_batons", None)
    assert menu.run("delete") and "smile_batons" not in doc.tiers.names
    qtbot.waitUntil(lambda: not doc.busy, timeout=10000)
    assert "smile_batons" not in doc.tiers.names  # the speech that came keeps it deleted
    assert wb.window.timeline.tier_rows.names == doc.tiers.names
    shown = doc.tiers.names
    # the words are the markup: never deleted nor renamed
    wb.window.timeline.editor.choose("words", None)
    assert not menu.run("delete")
    assert "cannot be deleted" in wb.window.statusBar().currentMessage()
    # saved and exported as they are
    assert actions.save_as(tmp_path / "tiers.ruthwb")
    assert load_document(tmp_path / "tiers.ruthwb").tiers.names == shown
    assert actions.export_file(tmp_path / "tiers.TextGrid")
    assert load_textgrid(tmp_path / "tiers.TextGrid").names == shown
    # and every step undoes, in order
    for _ in range(4):
        assert doc.undo()
    assert "gaze" not in doc.tiers.names and "smile_batons" in doc.tiers.names


def test_a_tier_name_taken_or_empty_is_refused(bench) -> None:  # type: ignore[no-untyped-def]
    wb, actions, answers = bench
    menu = wb.window.tier_menu
    wb.window.timeline.editor.choose("brow", None)
    answers += [("smile", True), ("  ", True)]
    assert not menu.run("add_point")
    assert "there is a tier 'smile' already" in wb.window.statusBar().currentMessage()
    assert not menu.run("rename")


def test_set_vocabulary_from_the_context_menu_checks_kept_and_reopened(bench, qtbot, tmp_path) -> None:  # type: ignore[no-untyped-def]
    """Tier ▸ Set vocabulary…: the coder's own list for the brow tier; a label outside it is
    a problem at once, free labels take any; saved in the .ruthwb and applied on reopening."""
    from workbench.qt.tiermenu import FREE, OWN

    wb, actions, answers = bench
    menu_of = wb.window.tier_menu
    picks: list[tuple[str, bool]] = []
    menu_of.pick = lambda *_a: picks.pop(0)
    doc = wb.document
    assert not [p for p in doc.problems if not p.is_note]
    picks.append((OWN, True))
    answers.append(("4, 1+2?", True))  # the coder's own labels: "1+2" is no longer one
    right_click_row(wb, "brow")
    click_menu_item(qtbot, menu_of.context, "Set vocabulary")
    assert doc.template.vocabularies()["brow"].values == ("4", "1+2?")
    brow_problems = [p for p in doc.problems if "brow" in str(p) and not p.is_note]
    assert brow_problems, doc.problems
    path = tmp_path / "own.ruthwb"
    assert actions.save_as(path)
    assert load_document(path).settings["vocabulary:brow"] == "values:4|1+2?"
    picks.append((FREE, True))
    assert menu_of.run("vocabulary")
    assert "brow" not in doc.template.vocabularies()
    assert not [p for p in doc.problems if "brow" in str(p) and not p.is_note]
    with qtbot.waitSignal(wb.qdoc.busy, check_params_cb=lambda b: not b, timeout=10000):
        wb.session.open(path)
    assert doc.template.vocabularies()["brow"].values == ("4", "1+2?")  # the file's choice
