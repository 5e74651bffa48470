"""Nothing is lost (issue 8, item 6), in the window with the real keys: closing or quitting
with unsaved edits asks Save / Discard / Cancel; the title shows unsaved state; the
recovery file lives until the document is saved or the edits discarded; Save As removes
the untitled document's recovery; an untitled recording's audio, opened again, offers its
recovery at once; a recovery file that cannot be read is kept, renamed and reported."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest
from PySide6.QtCore import Qt, QTimer
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QMessageBox

from ruth_engine.align.text import text_markup
from workbench import files
from workbench.autosave import recovery_path
from workbench.docfile import WorkbenchFile, document_text, load_document, save_document
from workbench.edits import Relabel
from workbench.qt.menus import FileActions
from workbench_fakes import EXAMPLE, figure6_markup
from recording_fakes import FakeAligner, recording_wav

FIGURE6_TEXT = "far greater than any similar object ever discovered"


@pytest.fixture
def bench(workbench, tmp_path):  # type: ignore[no-untyped-def]
    workbench.session.aligner = FakeAligner()
    actions = FileActions(workbench.window, workbench.session, workbench.qdoc)
    yield workbench, actions
    actions.close()


def idle(qtbot, wb):  # type: ignore[no-untyped-def]
    return qtbot.waitSignal(wb.qdoc.busy, check_params_cb=lambda busy: not busy, timeout=10000)


def active(wb, qtbot) -> None:  # type: ignore[no-untyped-def]
    with qtbot.waitActive(wb.window):  # keys go to the focused widget of the active window
        wb.window.activateWindow()


def a_document(tmp_path: Path) -> Path:
    doc = tmp_path / "fig6.ruthwb"
    save_document(WorkbenchFile(figure6_markup()), doc)
    os.utime(doc, (time.time() - 60,) * 2)
    return doc


def relabel_brow(wb, to: str = "4") -> None:  # type: ignore[no-untyped-def]
    brow = wb.document.tiers.interval_tier("brow")
    assert wb.document.edit(Relabel("brow", 0, to)), brow


def answer(actions: FileActions, button: QMessageBox.StandardButton, seen: list[str]) -> None:
    """Click ``button`` of the Save / Discard / Cancel question once it shows."""
    def click() -> None:
        box = actions.close_box
        if box is None or not box.isVisible():
            QTimer.singleShot(20, click)
            return
        seen.append(box.text())
        QTest.mouseClick(box.button(button), Qt.MouseButton.LeftButton)
    QTimer.singleShot(0, click)


def test_the_title_shows_unsaved_edits_until_saved(bench, qtbot, tmp_path) -> None:  # type: ignore[no-untyped-def]
    wb, actions = bench
    doc = a_document(tmp_path)
    with idle(qtbot, wb):
        wb.session.open(doc)
    assert wb.window.windowTitle() == "fig6.ruthwb[*] — RUTH Workbench"
    assert not wb.window.isWindowModified() and not actions.modified
    relabel_brow(wb)
    assert wb.window.isWindowModified() and actions.modified
    active(wb, qtbot)
    QTest.keyClick(wb.window, Qt.Key.Key_S, Qt.KeyboardModifier.ControlModifier)
    assert not wb.window.isWindowModified(), wb.window.statusBar().currentMessage()
    assert load_document(doc).markup.words[2].value("brow") == "4"


def test_ctrl_q_with_unsaved_edits_asks_and_cancel_keeps_everything(bench, qtbot, tmp_path) -> None:  # type: ignore[no-untyped-def]
    wb, actions = bench
    doc = a_document(tmp_path)
    with idle(qtbot, wb):
        wb.session.open(doc)
    relabel_brow(wb)
    actions.autosaver.write_now()
    recovery = recovery_path(doc)
    assert recovery.exists()
    seen: list[str] = []
    active(wb, qtbot)
    answer(actions, QMessageBox.StandardButton.Cancel, seen)
    QTest.keyClick(wb.window, Qt.Key.Key_Q, Qt.KeyboardModifier.ControlModifier)
    assert seen == ["Save the edits of fig6.ruthwb before closing?"]
    assert wb.window.isVisible() and recovery.exists()
    assert wb.document.markup.words[2].value("brow") == "4"
    answer(actions, QMessageBox.StandardButton.Discard, seen)
    active(wb, qtbot)
    QTest.keyClick(wb.window, Qt.Key.Key_Q, Qt.KeyboardModifier.ControlModifier)
    assert len(seen) == 2 and not wb.window.isVisible()
    assert not recovery.exists(), "discarded edits leave no recovery"
    assert load_document(doc).markup.words[2].value("brow") == "1+2"  # the file as it was


def test_closing_the_window_can_save_first(bench, qtbot, tmp_path) -> None:  # type: ignore[no-untyped-def]
    wb, actions = bench
    doc = a_document(tmp_path)
    with idle(qtbot, wb):
        wb.session.open(doc)
    relabel_brow(wb)
    seen: list[str] = []
    answer(actions, QMessageBox.StandardButton.Save, seen)
    assert wb.window.close()  # what the window's close button does
    assert seen and not wb.window.isVisible()
    assert load_document(doc).markup.words[2].value("brow") == "4"
    assert not recovery_path(doc).exists()


def test_no_question_without_edits(bench, qtbot, tmp_path) -> None:  # type: ignore[no-untyped-def]
    wb, actions = bench
    with idle(qtbot, wb):
        wb.session.open(a_document(tmp_path))
    assert wb.window.close() and actions.close_box is None


def open_untitled_recording(wb, qtbot, audio: Path) -> None:  # type: ignore[no-untyped-def]
    with idle(qtbot, wb):
        files.open_recording(wb.session, audio, text_markup(FIGURE6_TEXT, "<typed>"), plain=True)


def test_save_as_removes_the_untitled_recordings_recovery(bench, qtbot, tmp_path) -> None:  # type: ignore[no-untyped-def]
    wb, actions = bench
    audio = recording_wav(tmp_path)
    open_untitled_recording(wb, qtbot, audio)
    with idle(qtbot, wb):
        assert wb.document.edit(files_add_accent(wb))
    assert actions.autosaver.write_now()
    untitled = recovery_path(audio)
    assert untitled.exists()
    assert actions.save_as(tmp_path / "take1.ruthwb")
    assert not untitled.exists(), "the untitled document's recovery goes with Save As"
    assert not recovery_path(tmp_path / "take1.ruthwb").exists()
    assert not wb.window.isWindowModified()


def files_add_accent(wb):  # type: ignore[no-untyped-def]
    from workbench.edits import AddPoint

    word = wb.document.tiers.interval_tier("words").items[3]
    return AddPoint("tones", round((word.start + word.end) / 2, 4), "H*")


def test_reopening_an_untitled_recording_offers_its_recovery_at_once(bench, qtbot, tmp_path) -> None:  # type: ignore[no-untyped-def]
    wb, actions = bench
    audio = recording_wav(tmp_path)
    os.utime(audio, (time.time() - 60,) * 2)
    open_untitled_recording(wb, qtbot, audio)
    with idle(qtbot, wb):
        assert wb.document.edit(files_add_accent(wb))
    assert actions.autosaver.write_now()
    coded = wb.document.tiers
    recovery = recovery_path(audio)
    # the workbench stops without a word (the kill -9 test does it for real)
    actions.ask_on_close = False
    wb.document.set_markup(None)
    messages: list[str] = []
    wb.qdoc.status.connect(messages.append)
    with qtbot.waitSignal(actions.recovery_offered, timeout=10000):
        wb.session.open(audio)  # no transcript beside it: no question, its coding at once
    qtbot.waitUntil(lambda: not wb.document.busy, timeout=10000)
    assert wb.document.markup is not None and wb.document.markup.words[3].value("accent") == "H*"
    assert wb.document.tiers == coded  # every coded time as it was
    assert recovery.exists() and actions.modified and wb.window.isWindowModified()
    assert any("Recovered the autosaved edits" in m for m in messages)


@pytest.mark.parametrize("damage", ["truncated", "newer"])
def test_an_unreadable_recovery_file_is_kept_renamed_and_reported(bench, qtbot, tmp_path, damage) -> None:  # type: ignore[no-untyped-def]
    wb, actions = bench
    doc = a_document(tmp_path)
    recovery = recovery_path(doc)
    recovery.parent.mkdir(parents=True, exist_ok=True)
    text = document_text(WorkbenchFile(files.with_attribute(figure6_markup(), 2, "brow", "4")),
                         recovery)
    text = text[:len(text) // 2] if damage == "truncated" else \
        text.replace('"version": 2', '"version": 99')
    recovery.write_text(text, "utf-8")
    messages: list[str] = []
    wb.qdoc.status.connect(messages.append)
    with idle(qtbot, wb):
        wb.session.open(doc)
    assert not recovery.exists()
    kept = [p for p in recovery.parent.iterdir() if p.name.startswith(recovery.name[:-7])
            and ".unreadable-" in p.name]
    assert len(kept) == 1 and kept[0].read_text("utf-8") == text, "kept, byte for byte"
    said = [m for m in messages if "cannot be read" in m]
    assert said and str(kept[0]) in said[0]
    assert not actions.banner.isVisible()
    kept[0].unlink()
