"""The File menu in the window: its actions and shortcuts, save and export through it,
and the recovery banner offering autosaved edits when a document is opened again."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest
from PySide6.QtCore import Qt

from ruth_engine.markup.reader import read_markup
from workbench import files
from workbench.autosave import recovery_path
from workbench.docfile import WorkbenchFile, load_document, save_document
from workbench.qt.menus import FileActions
from workbench_fakes import EXAMPLE, figure6_markup


@pytest.fixture
def file_actions(workbench) -> FileActions:  # type: ignore[no-untyped-def]
    actions = FileActions(workbench.window, workbench.session, workbench.qdoc)
    yield actions  # type: ignore[misc]
    actions.close()


def open_and_wait(wb, qtbot, path: Path) -> None:  # type: ignore[no-untyped-def]
    with qtbot.waitSignal(wb.qdoc.busy, check_params_cb=lambda busy: not busy, timeout=10000):
        wb.session.open(path)


def test_the_file_menu_has_its_commands_and_shortcuts(workbench, file_actions) -> None:  # type: ignore[no-untyped-def]
    menu = workbench.window.menuBar().actions()[0]
    assert menu.text() == "&File"
    shortcuts = {n: a.shortcut().toString() for n, a in file_actions.actions.items()}
    assert shortcuts["open"] == "Ctrl+Shift+O" and shortcuts["save"] == "Ctrl+S"  # Ctrl+O: zoom out
    assert shortcuts["save_as"] == "Ctrl+Shift+S" and shortcuts["import"] == "Ctrl+Shift+I"
    assert {"export.ruth", "export.textgrid", "export.eaf", "export.json",
            "open_recording", "attach_recording", "mode_festival", "mode_recording"} <= set(shortcuts)
    assert file_actions.actions["mode_festival"].isChecked()
    assert not file_actions.actions["mode_recording"].isEnabled()  # no recording yet


def test_save_as_then_ctrl_s_writes_the_document(workbench, file_actions, qtbot, tmp_path) -> None:  # type: ignore[no-untyped-def]
    open_and_wait(workbench, qtbot, EXAMPLE)
    path = tmp_path / "fig6"
    assert file_actions.save_as(path)
    saved = tmp_path / "fig6.ruthwb"
    assert load_document(saved).markup == figure6_markup()
    assert workbench.window.windowTitle().startswith("fig6.ruthwb")
    os.utime(saved, (1, 1))
    # Xvfb has no window manager, so no window is active and shortcuts do not fire:
    # trigger the action Ctrl+S is bound to (test_the_file_menu_has_... checks the binding)
    file_actions.actions["save"].trigger()
    assert saved.stat().st_mtime > 1  # saved again under its name, without a dialog


def test_export_through_the_menu_commands(workbench, file_actions, qtbot, tmp_path) -> None:  # type: ignore[no-untyped-def]
    open_and_wait(workbench, qtbot, EXAMPLE)
    assert file_actions.export_file(tmp_path / "a.ruth")
    assert read_markup(tmp_path / "a.ruth") == figure6_markup()
    assert file_actions.export_file(tmp_path / "a.eaf") and (tmp_path / "a.eaf").stat().st_size
    assert not file_actions.export_file(tmp_path / "a.docx")
    assert "Not exported" in workbench.window.statusBar().currentMessage()


def test_reopening_after_a_crash_offers_the_autosaved_edits(workbench, file_actions, qtbot, tmp_path) -> None:  # type: ignore[no-untyped-def]
    doc = tmp_path / "fig6.ruth"
    doc.write_text(EXAMPLE.read_text("utf-8"), "utf-8")
    os.utime(doc, (time.time() - 60,) * 2)
    edited = files.with_attribute(figure6_markup(), 2, "brow", "4")
    recovery = recovery_path(doc)
    recovery.parent.mkdir(parents=True, exist_ok=True)
    save_document(WorkbenchFile(edited, recovery_of=doc), recovery)
    with qtbot.waitSignal(file_actions.recovery_offered, timeout=5000) as offered:
        open_and_wait(workbench, qtbot, doc)
    assert offered.args == [recovery]
    banner = file_actions.banner
    assert banner.isVisible() and "Fig6.ruth has unsaved edits from" in banner.label.text()
    assert workbench.document.markup.words[2].value("brow") == "1+2"  # nothing taken yet
    with qtbot.waitSignal(workbench.qdoc.busy, check_params_cb=lambda busy: not busy, timeout=10000):
        qtbot.mouseClick(banner.recover_button, Qt.MouseButton.LeftButton)
    assert not banner.isVisible()
    assert workbench.document.markup.words[2].value("brow") == "4"
    assert workbench.document.path == doc
    qtbot.waitUntil(lambda: recovery.exists() and load_document(recovery).markup.words[2]
                    .value("brow") == "4", timeout=5000)  # still protected until saved
    file_actions.close()
    assert not recovery.exists()  # a clean exit


def test_discarding_the_offer_removes_the_recovery_file(workbench, file_actions, qtbot, tmp_path) -> None:  # type: ignore[no-untyped-def]
    doc = tmp_path / "fig6.ruth"
    doc.write_text(EXAMPLE.read_text("utf-8"), "utf-8")
    os.utime(doc, (time.time() - 60,) * 2)
    recovery = recovery_path(doc)
    recovery.parent.mkdir(parents=True, exist_ok=True)
    save_document(WorkbenchFile(files.with_attribute(figure6_markup(), 2, "brow", "4")), recovery)
    open_and_wait(workbench, qtbot, doc)
    qtbot.mouseClick(file_actions.banner.discard_button, Qt.MouseButton.LeftButton)
    assert not recovery.exists() and not file_actions.banner.isVisible()
    assert workbench.document.markup.words[2].value("brow") == "1+2"
