"""Imports keep what they read (issue 8, items 4 and 5) and the screen, the problems and the
exports never disagree (item 7), in the window: File ▸ Import of a TextGrid keeps its timed
words, phones, points and tiers of its own (shown, editable with the mouse, exported); an
EAF opened links its recording and footage (MEDIA_DESCRIPTOR); a ToBI label RUTH does not
animate as written is shown on its tier with what RUTH does instead; an edit the aligner
refuses is kept and shown as a problem on its tier, with every other problem listed at
once, and the exports say what the screen says."""

from __future__ import annotations

import shutil
from dataclasses import replace
from pathlib import Path

import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtTest import QTest

from ruth_engine.tiers.eaf import load_eaf, save_eaf
from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier
from ruth_engine.tiers.textgrid import load_textgrid, save_textgrid
from workbench.edits import Relabel
from workbench.qt.menus import FileActions
from workbench_fakes import EXAMPLE
from recording_fakes import FakeAligner, recording_wav
from test_workbench_footage import make_counter_video


@pytest.fixture
def bench(workbench, qtbot, tmp_path):  # type: ignore[no-untyped-def]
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
    assert row is not None, tier
    return tl.graphics.mapFromScene(tl.tiers.vb.mapViewToScene(QPointF(t, row + 0.5)))


def a_coding(wb, tmp_path: Path) -> Path:  # type: ignore[no-untyped-def]
    """The document's tiers as a coder leaves them in Praat: a boundary moved, an H* at
    the coder's own time, a ToBI label RUTH does not animate as written, tiers of its own."""
    tiers = wb.document.tiers
    words = tiers.interval_tier("words").items
    k = next(k for k in range(len(words) - 1) if words[k].end == words[k + 1].start)
    t = words[k].end + 0.0123456
    moved = tuple(replace(w, end=t) if i == k else replace(w, start=t) if i == k + 1 else w
                  for i, w in enumerate(words))
    tones = tiers.point_tier("tones").items
    first = tones[0]
    coder = Point(round(first.time + 0.0173, 6), first.label)  # at the F0 peak, say
    uncertain = Point(round(words[3].start + 0.3 * (words[3].end - words[3].start), 6), "X*?")
    tiers = tiers.with_tier(IntervalTier("words", moved)).with_tier(
        PointTier("tones", tuple(sorted((coder, uncertain) + tones[1:], key=lambda p: p.time))))
    tiers = tiers.with_tier(IntervalTier("gesture", (Interval(0.21, 0.734, "beat"),)))
    tiers = tiers.with_tier(PointTier("comments", (Point(0.5, "check this"),)))
    path = tmp_path / "coded.TextGrid"
    save_textgrid(tiers, path)
    return path


def test_import_keeps_every_time_and_the_coders_own_tiers_editable(bench, qtbot, tmp_path) -> None:  # type: ignore[no-untyped-def]
    wb, actions, audio = bench
    path = a_coding(wb, tmp_path)
    grid = load_textgrid(path)
    with idle(qtbot, wb):
        actions.import_file(path)
    doc = wb.document
    for tier in grid.tiers:
        assert doc.tiers.get(tier.name) == tier, tier.name  # every time, to the digit
    rows = wb.window.timeline.tier_rows
    assert "gesture" in rows.names and "comments" in rows.names  # shown
    # the X*? is kept, and the window says what RUTH animates instead
    [x] = [p for p in doc.tiers.point_tier("tones").items if p.label == "X*?"]
    [note] = [p for p in doc.problems if p.is_note and p.tier == "tones" and p.start == x.time]
    assert "H*" in note.message, note.message  # what RUTH animates instead
    assert any(tier == "tones" for tier, _ in rows.problem_boxes)
    # a tier of the coder's own is edited with the mouse: a double click adds an interval
    words = doc.tiers.interval_tier("words").items
    where = (words[-1].start + words[-1].end) / 2
    view = wb.window.timeline.graphics.viewport()
    with qtbot.waitActive(wb.window):
        wb.window.activateWindow()
    at = pixel(wb, "gesture", where)
    QTest.mouseClick(view, Qt.MouseButton.LeftButton, pos=at)  # as a real double click comes
    QTest.mouseDClick(view, Qt.MouseButton.LeftButton, pos=at)
    QTest.mouseRelease(view, Qt.MouseButton.LeftButton, pos=at)
    editor = wb.window.timeline.editor.label_editor
    qtbot.waitUntil(editor.isVisible)
    QTest.keyClicks(editor, "nod")
    QTest.keyClick(editor, Qt.Key.Key_Return)
    gesture = doc.tiers.interval_tier("gesture").items
    assert [g.label for g in gesture] == ["beat", "nod"]
    qtbot.waitUntil(lambda: not doc.busy, timeout=10000)
    # every export keeps them: TextGrid exactly, EAF to the millisecond
    assert actions.export_file(tmp_path / "out.TextGrid")
    out = load_textgrid(tmp_path / "out.TextGrid")
    for tier in doc.tiers.tiers:
        assert out.get(tier.name) == tier, tier.name
    assert actions.export_file(tmp_path / "out.eaf")
    eaf = load_eaf(tmp_path / "out.eaf")
    assert [i.label for i in eaf.interval_tier("gesture").items] == ["beat", "nod"]
    assert eaf.point_tier("comments") is not None or "comments" in eaf.names


def test_an_eaf_opens_with_the_recording_and_footage_it_links(bench, qtbot, tmp_path) -> None:  # type: ignore[no-untyped-def]
    wb, actions, audio = bench
    media = tmp_path / "media"
    media.mkdir()
    recording = media / "session3.wav"  # not the EAF's name: only its descriptor says it
    shutil.copy(audio, recording)
    video = make_counter_video(media / "session3.mp4")
    coding = tmp_path / "codings"
    coding.mkdir()
    eaf = coding / "coder2.eaf"
    save_eaf(wb.document.tiers, eaf, media=recording, video=video)
    wb.session.set_media(replace(wb.session.media, recording=None), None)
    with idle(qtbot, wb):
        wb.session.open(eaf)
    assert wb.session.media.mode == "recording"
    assert wb.session.media.recording == recording.resolve()
    assert wb.window.footage.path == video.resolve()
    assert wb.document.coded
    read = load_eaf(eaf)
    for tier in read.tiers:
        assert wb.document.tiers.get(tier.name) == tier, tier.name
    # and the EAF written links both again
    assert actions.export_file(tmp_path / "again.eaf")
    text = (tmp_path / "again.eaf").read_text("utf-8")
    assert "session3.wav" in text and "session3.mp4" in text


def test_a_refused_relabel_is_kept_shown_as_a_problem_and_exported_as_shown(bench, qtbot, tmp_path) -> None:  # type: ignore[no-untyped-def]
    wb, actions, audio = bench
    doc = wb.document
    words = doc.tiers.interval_tier("words").items
    spoken = doc.loaded
    with idle(qtbot, wb):
        assert doc.edit(Relabel("words", 1, "elephant"))  # the fake aligner refuses it
    assert doc.tiers.interval_tier("words").items[1].label == "elephant"  # kept
    [refused] = doc.speech_problems
    assert refused.tier == "words" and (refused.start, refused.end) == (words[1].start,
                                                                       words[1].end)
    assert "does not fit" in refused.message
    listed = wb.window.problem_list
    assert any("does not fit" in listed.item(i).text() for i in range(listed.count()))
    assert "elephant" in wb.window.markup_text.toPlainText()  # the Markup tab agrees
    assert doc.loaded is spoken  # the last good speech stays
    assert actions.export_file(tmp_path / "out.TextGrid")
    assert load_textgrid(tmp_path / "out.TextGrid").interval_tier("words").items[1].label \
        == "elephant"  # the export says what the screen says
    assert not actions.export_file(tmp_path / "out.json")  # a schedule would not
    assert "refused" in wb.window.statusBar().currentMessage()
    with idle(qtbot, wb):
        assert doc.undo()
    assert not doc.speech_problems and not [p for p in doc.problems if not p.is_note]


def test_every_problem_is_listed_at_once(bench, qtbot) -> None:  # type: ignore[no-untyped-def]
    wb, actions, audio = bench
    doc = wb.document
    brow = doc.tiers.interval_tier("brow").items[0]
    assert doc.edit(Relabel("brow", 0, "elephant-raise"))  # out of the vocabulary
    batons = doc.tiers.point_tier("jog_batons").items
    words = doc.tiers.interval_tier("words").items
    # a baton on a word with no accent: a markup rule, listed beside the label problem
    plain = next(w for w in words if not any(w.start < p.time <= w.end
                                             for p in doc.tiers.point_tier("tones").items))
    from workbench.edits import AddPoint
    assert doc.edit(AddPoint("jog_batons", (plain.start + plain.end) / 2, "D*"))
    problems = [p for p in doc.problems if not p.is_note]
    assert any("elephant-raise" in p.message and p.tier == "brow" for p in problems)
    assert any(p.tier == "jog_batons" for p in problems), problems
    assert len(batons) + 1 == len(doc.tiers.point_tier("jog_batons").items)
    del brow
