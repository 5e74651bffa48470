"""Coded times are kept (issue 8, item 1), in the window with the real mouse: in recording
mode a dragged word boundary stays where the coder put it, in the document, the .ruthwb and
every export, and the phones inside follow proportionally; the speech arriving later never
retimes the coded tiers (the schedule, the prediction, is derived on them); in Festival
mode the tiers follow the synthesised speech and the window says so; back in recording
mode, the recording's coded times come back, never the synthetic ones."""

from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtCore import QPoint, QPointF

from ruth_engine.tiers.eaf import load_eaf
from ruth_engine.tiers.textgrid import load_textgrid
from workbench import files
from workbench.docfile import load_document
from workbench.qt.menus import FileActions
from workbench_fakes import EXAMPLE
from recording_fakes import FakeAligner, recording_wav


@pytest.fixture
def coded_bench(workbench, qtbot, tmp_path):  # type: ignore[no-untyped-def]
    workbench.session.aligner = FakeAligner()
    actions = FileActions(workbench.window, workbench.session, workbench.qdoc)
    audio = recording_wav(tmp_path)
    (tmp_path / "take1.ruth").write_text(EXAMPLE.read_text("utf-8"), "utf-8")
    with idle(qtbot, workbench):
        workbench.session.open(audio)
    qtbot.waitUntil(lambda: workbench.window.timeline.tiers.vb.width() > 100)
    yield workbench, actions, audio
    actions.close()


def idle(qtbot, wb):  # type: ignore[no-untyped-def]
    return qtbot.waitSignal(wb.qdoc.busy, check_params_cb=lambda busy: not busy, timeout=10000)


def pixel(wb, tier: str, t: float) -> QPoint:  # type: ignore[no-untyped-def]
    tl = wb.window.timeline
    row = tl.tier_rows.row_of(tier)
    return tl.graphics.mapFromScene(tl.tiers.vb.mapViewToScene(QPointF(t, row + 0.5)))


def drag(wb, qtbot, a: QPoint, b: QPoint) -> None:  # type: ignore[no-untyped-def]
    from PySide6.QtCore import Qt
    from PySide6.QtTest import QTest

    view = wb.window.timeline.graphics.viewport()
    QTest.mousePress(view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, pos=a)
    for k in range(1, 9):
        qtbot.wait(15)
        QTest.mouseMove(view, a + (b - a) * (k / 8))
    QTest.mouseRelease(view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, pos=b)


def words(wb):  # type: ignore[no-untyped-def]
    return wb.document.tiers.interval_tier("words").items


def phones_in(wb, a: float, b: float):  # type: ignore[no-untyped-def]
    return [p for p in wb.document.tiers.interval_tier("phones").items
            if a - 1e-9 <= p.start and p.end <= b + 1e-9]


def test_a_dragged_word_boundary_is_kept_everywhere_and_its_phones_follow(coded_bench, qtbot, tmp_path) -> None:  # type: ignore[no-untyped-def]
    wb, actions, audio = coded_bench
    doc = wb.document
    assert doc.coded and "coded times" in wb.window.times_label.text()
    k = next(k for k in range(len(words(wb)) - 1) if words(wb)[k].end == words(wb)[k + 1].start)
    greater, than = words(wb)[k], words(wb)[k + 1]  # two words that touch
    old = greater.end
    phones_before = phones_in(wb, greater.start, than.end)
    new = round(old - 0.4 * (old - greater.start), 3)  # 40 % into "greater"
    with idle(qtbot, wb):
        drag(wb, qtbot, pixel(wb, "words", old), pixel(wb, "words", new))
    moved = words(wb)[k].end
    assert abs(moved - new) < 0.01 and words(wb)[k + 1].start == moved
    # the phones of both words, stretched with them, in the same order and labels
    phones_after = phones_in(wb, greater.start, than.end)
    assert [p.label for p in phones_after] == [p.label for p in phones_before]
    for p, q in zip(phones_before, phones_after):
        if p.end <= old:
            expected = greater.start + (p.end - greater.start) * (moved - greater.start) \
                / (old - greater.start)
        else:
            expected = moved + (p.end - old) * (than.end - moved) / (than.end - old)
        assert abs(q.end - expected) < 1e-9
    # the speech came: the coded boundary stays, and the prediction is timed on it
    assert words(wb)[k].end == moved
    assert doc.loaded.schedule.words[k].end == moved
    assert doc.loaded.schedule.words[k + 1].start == moved
    coded = doc.tiers
    # the .ruthwb and every export keep it
    saved = tmp_path / "take1.ruthwb"
    assert actions.save_as(saved)
    assert load_document(saved).tiers == coded and load_document(saved).coded
    assert actions.export_file(tmp_path / "out.TextGrid")
    grid = load_textgrid(tmp_path / "out.TextGrid")
    assert grid.interval_tier("words").items == coded.interval_tier("words").items
    assert grid.interval_tier("phones").items == coded.interval_tier("phones").items
    assert actions.export_file(tmp_path / "out.eaf")
    eaf_words = load_eaf(tmp_path / "out.eaf").interval_tier("words").items
    assert abs(eaf_words[k].end - moved) <= 0.0005  # EAF keeps milliseconds
    # and the document opened again has it, with no speech retiming it
    with idle(qtbot, wb):
        wb.session.open(saved)
    assert doc.tiers == coded and doc.loaded.schedule.words[k].end == moved


def test_festival_mode_follows_the_speech_and_recording_mode_gets_the_coded_times_back(coded_bench, qtbot) -> None:  # type: ignore[no-untyped-def]
    wb, actions, audio = coded_bench
    doc = wb.document
    greater = words(wb)[1]
    new = round(greater.end - 0.3 * (greater.end - greater.start), 3)
    with idle(qtbot, wb):
        drag(wb, qtbot, pixel(wb, "words", greater.end), pixel(wb, "words", new))
    coded = doc.tiers
    with idle(qtbot, wb):
        actions.actions["mode_festival"].trigger()
    assert "Festival" in wb.window.times_label.text() and not doc.coded
    spoken = doc.loaded.schedule.words
    assert [(w.start, w.end) for w in words(wb)] == [(w.start, w.end) for w in spoken]
    assert words(wb)[1].end != coded.interval_tier("words").items[1].end
    saved_tiers, saved_coded = doc.record_tiers()  # saving now keeps the coding
    assert saved_tiers == coded and saved_coded
    with idle(qtbot, wb):
        actions.actions["mode_recording"].trigger()
    assert doc.coded and "coded times" in wb.window.times_label.text()
    assert doc.tiers == coded, "the recording's coded times, never the synthetic ones"


def test_a_label_edited_in_festival_mode_keeps_the_coded_times(coded_bench, qtbot) -> None:  # type: ignore[no-untyped-def]
    from workbench.edits import Relabel

    wb, actions, audio = coded_bench
    doc = wb.document
    coded = doc.tiers
    with idle(qtbot, wb):
        actions.actions["mode_festival"].trigger()
    with idle(qtbot, wb):
        assert doc.edit(Relabel("brow", 0, "4"))
    with idle(qtbot, wb):
        actions.actions["mode_recording"].trigger()
    brow = doc.tiers.interval_tier("brow").items[0]
    assert brow.label == "4"
    old = coded.interval_tier("brow").items[0]
    assert (brow.start, brow.end) == (old.start, old.end)
    for name in ("words", "phones", "tones", "jog_batons"):
        assert doc.tiers.get(name) == coded.get(name), name


def test_the_face_by_rule_or_as_coded_and_the_comparison_view(coded_bench, qtbot) -> None:  # type: ignore[no-untyped-def]
    from PySide6.QtCore import Qt
    from PySide6.QtTest import QTest

    from ruth_engine.schedule.coded import match_actions

    wb, actions, audio = coded_bench
    doc, window = wb.document, wb.window
    comparison = window.comparison
    brow = doc.tiers.interval_tier("brow").items[0]
    assert doc.animate == "rule" and comparison.actions["rule"].isChecked()
    predicted = next(a for a in doc.loaded.schedule.actions
                     if a.channel == "brow" and a.kind == "underliner")
    by_rule = [doc.face_at(t / 100) for t in range(int(doc.duration * 100))]
    # the tool bar's "As coded", clicked with the mouse
    from PySide6.QtWidgets import QToolBar

    bar = next(b for b in window.findChildren(QToolBar) if b.objectName() == "faceBar")
    button = bar.widgetForAction(comparison.actions["coded"])
    qtbot.mouseClick(button, Qt.MouseButton.LeftButton)
    assert doc.animate == "coded" and comparison.actions["coded"].isChecked()
    driven = next(a for a in doc.driven_schedule().actions if a.channel == "brow")
    assert (driven.start, driven.end) == (brow.start, brow.end)  # the coded edges
    as_coded = [doc.face_at(t / 100) for t in range(int(doc.duration * 100))]
    assert as_coded != by_rule
    # the comparison lists every coded action, coded and predicted, deltas in ms
    matches = match_actions(doc.coded_schedule())
    table = comparison.table
    assert table.rowCount() == len(matches) == len(doc.coded_schedule().coded) > 2
    r = next(i for i, m in enumerate(matches) if m.coded.channel == "brow")
    assert table.item(r, 3).text() == f"{brow.start:.3f}"
    assert table.item(r, 6).text() == f"{predicted.start:.3f}"
    assert table.item(r, 9).text() == f"{(brow.start - predicted.start) * 1000:+.0f}"
    assert table.item(r, 11).text() == f"{(brow.end - predicted.end) * 1000:+.0f}"
    # a click on a row puts the cursor on that coded action
    baton = next(i for i, m in enumerate(matches) if m.coded.peak is not None)
    rect = table.visualItemRect(table.item(baton, 0))
    QTest.mouseClick(table.viewport(), Qt.MouseButton.LeftButton, pos=rect.center())
    assert abs(doc.cursor - matches[baton].coded.peak) < 1e-9
    # back to the rules
    comparison.actions["rule"].trigger()
    assert [doc.face_at(t / 100) for t in range(int(doc.duration * 100))] == by_rule


def test_the_breaks_from_the_speech_follow_a_tone_added_on_coded_times(coded_bench, qtbot) -> None:  # type: ignore[no-untyped-def]
    from workbench.edits import AddPoint

    wb, actions, audio = coded_bench
    doc = wb.document
    words = doc.tiers.interval_tier("words").items
    tones = doc.tiers.point_tier("tones").items
    # a word whose end carries no tone yet: an L- there makes its break a 3
    k = next(i for i, w in enumerate(words[:-1])
             if not any(abs(p.time - w.end) < 0.02 for p in tones))
    breaks = {p.time: p.label for p in doc.tiers.point_tier("breaks").items}
    assert breaks[words[k].end] == "1"
    coded_words = doc.tiers.get("words")
    with idle(qtbot, wb):
        assert doc.edit(AddPoint("tones", words[k].end - 0.001, "L-"))
    breaks = {p.time: p.label for p in doc.tiers.point_tier("breaks").items}
    assert breaks[words[k].end] == "3"  # at the coded word end, exactly
    assert doc.tiers.get("words") == coded_words  # nothing coded moved


@pytest.mark.festival
def test_a_coding_the_aligner_refuses_opens_with_its_recordings_speech(workbench, qtbot, tmp_path) -> None:  # type: ignore[no-untyped-def]
    """bobby.wav with a coding whose words are all timed but relabelled ("mary rolled the
    barrel": the aligner's fit check refuses it as a transcript): opened in the window, it
    is in recording mode with the recording's speech, its schedule on the coded times, and
    the face moves as the speech plays."""
    from test_workbench_recording import bobby_coding

    wb = workbench
    wb.session.aligner = None  # the real one: pocketsphinx
    actions = FileActions(wb.window, wb.session, wb.qdoc)
    audio, coding = bobby_coding(tmp_path)
    coded = coding.interval_tier("word").items
    with idle(qtbot, wb):
        wb.session.open(tmp_path / "bobby.TextGrid")
    doc = wb.document
    assert actions.actions["mode_recording"].isChecked() and doc.loaded is not None
    assert not doc.speech_problems and "refuses" not in wb.window.statusBar().currentMessage()
    schedule = doc.loaded.schedule
    assert schedule.audio == "bobby.wav" and doc.loaded.duration == pytest.approx(1.195, abs=0.01)
    assert [(w.text, w.start, w.end) for w in schedule.words] == \
        [(w.label, w.start, w.end) for w in coded]
    assert words(wb) == coded  # the coder's tier, as read
    qtbot.waitUntil(lambda: wb.window.timeline.tiers.vb.width() > 100)
    faces: list[str] = []
    wb.window.viewport.painted.connect(lambda: faces.append(repr(doc.face_at(doc.cursor))))
    doc.set_cursor(0.0)
    wb.playback.play()
    qtbot.waitUntil(lambda: doc.cursor > 0.9, timeout=8000)
    wb.playback.stop()
    assert len(set(faces)) > 5  # the face moved as the recording played
    wb.window.grab().save(str(tmp_path / "coded_bobby.png"))
    actions.close()
