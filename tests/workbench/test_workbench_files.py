"""The workbench document file and the File menu's commands, without Qt: save and load
(round trip, media relative to the document), load errors with file and line, import and
export through the engine's readers and writers."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from ruth_engine.markup.reader import read_markup
from ruth_engine.schedule.io import load_schedule
from ruth_engine.tiers.eaf import load_eaf
from ruth_engine.tiers.textgrid import load_textgrid
from workbench import files
from workbench.docfile import (RECORDING, DocumentFileError, Media, WorkbenchFile,
                               document_text, load_document, parse_document, save_document)
from workbench_fakes import EXAMPLE, figure6_markup
from recording_fakes import recording_wav, sync_session


def sample_doc(tmp_path: Path) -> WorkbenchFile:
    media = Media(RECORDING, "slt", tmp_path / "media" / "take1.wav", tmp_path / "take1.mp4",
                  -0.25, "tobi-only")
    return WorkbenchFile(figure6_markup(), media, {"loop": True, "zoom": 1.5})


def test_a_document_round_trips_with_media_relative_to_it(tmp_path: Path) -> None:
    doc = sample_doc(tmp_path)
    path = tmp_path / "docs" / "fig6.ruthwb"
    path.parent.mkdir()
    save_document(doc, path)
    data = json.loads(path.read_text("utf-8"))
    assert data["format"] == "ruth-workbench" and data["version"] == 2
    assert data["media"]["recording"] == "../media/take1.wav"
    assert data["markup"][0].startswith("((far ((register") and len(data["markup"]) == 8
    assert load_document(path) == doc


def test_a_document_moved_with_its_media_still_finds_them(tmp_path: Path) -> None:
    doc = sample_doc(tmp_path)
    text = document_text(doc, tmp_path / "a" / "x.ruthwb")
    moved = parse_document(text, "x.ruthwb", tmp_path / "elsewhere" / "a")
    assert moved.media.recording == (tmp_path / "elsewhere" / "media" / "take1.wav").resolve()


@pytest.mark.parametrize(("change", "line", "words"), [
    (lambda t: t.replace('"mode": "recording"', '"mode": "radio"'), 4,
     "'mode': expected one of festival, recording, found 'radio'"),
    (lambda t: t.replace('"version": 2', '"version": 7'), 3, 'expected "version" 2'),
    (lambda t: t.replace('"footage_offset_s": -0.25', '"footage_offset_s": "soon"'), 10,
     "expected seconds (a number), found 'soon'"),
    (lambda t: t.replace('(jog \\"TR\\")', '(jog \\"TR\\" \\"x\\")'), 0, "markup line 1"),
    (lambda t: t.replace('"voice": "slt",', '"voice": "slt"'), 6, "not JSON: Expecting ','"),
])
def test_a_bad_document_names_the_line_and_what_was_expected(tmp_path: Path, change, line, words) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "bad.ruthwb"
    good = document_text(sample_doc(tmp_path), path)
    path.write_text(change(good), "utf-8")
    before = path.read_bytes()
    with pytest.raises(DocumentFileError) as caught:
        load_document(path)
    message = str(caught.value)
    assert message.startswith(f"{path}:"), message
    assert words in message
    if line:
        assert caught.value.line == line, message
    else:
        assert caught.value.line > 10, message  # the line inside the markup list
    assert path.read_bytes() == before  # nothing lost


def test_opening_a_document_shows_its_annotations_and_saving_writes_them(tmp_path: Path) -> None:
    session, doc, _ = sync_session()
    assert session.open(EXAMPLE) is not None and doc.loaded is not None
    path = tmp_path / "fig6.ruthwb"
    files.save(session, path)
    assert doc.path == path
    fresh, fresh_doc, _ = sync_session()
    fresh.open(path)
    assert fresh_doc.markup == figure6_markup() and fresh_doc.loaded is not None
    assert fresh.media.mode == "festival" and fresh_doc.path == path


def test_an_unreadable_document_leaves_the_open_one_and_says_why(tmp_path: Path) -> None:
    session, doc, _ = sync_session()
    session.open(EXAMPLE)
    shown = doc.loaded
    said: list[str] = []
    doc.status_changed.connect(said.append)
    bad = tmp_path / "bad.ruthwb"
    bad.write_text('{"format": "ruth-workbench",\n "version": 1,\n "markup": 3}\n', "utf-8")
    assert session.open(bad) is None
    assert doc.loaded is shown and doc.markup == figure6_markup()
    assert said[-1] == (f'Cannot open {bad}:3: expected "markup": a list of lines of '
                        "RUTH markup")  # the file named once


def test_export_markup_textgrid_eaf_and_schedule_through_the_engine(tmp_path: Path) -> None:
    session, doc, _ = sync_session()
    session.open(EXAMPLE)
    for name in ("out.ruth", "out.TextGrid", "out.eaf", "out.json"):
        files.export(session, tmp_path / name)
    assert read_markup(tmp_path / "out.ruth") == figure6_markup()
    grid = load_textgrid(tmp_path / "out.TextGrid")
    assert [i.label for i in grid.interval_tier("words").items if i.label][:2] == ["far", "greater"]
    assert "brow" in load_eaf(tmp_path / "out.eaf").names
    schedule = load_schedule(tmp_path / "out.json")
    assert schedule.audio == "out.wav" and (tmp_path / "out.wav").stat().st_size > 1000
    assert schedule.words == doc.loaded.schedule.words  # type: ignore[union-attr]


def test_exported_tiers_open_and_import_again(tmp_path: Path) -> None:
    session, doc, _ = sync_session()
    session.open(EXAMPLE)
    files.export(session, tmp_path / "fig6.TextGrid")
    other, other_doc, _ = sync_session()
    other.open(tmp_path / "fig6.TextGrid")
    assert other_doc.markup is not None
    assert [w.value("accent") for w in other_doc.markup.words] == \
        [w.value("accent") for w in figure6_markup().words]
    edited = tmp_path / "edited.ruth"
    edited.write_text(EXAMPLE.read_text("utf-8").replace('(brow "1+2")', '(brow "4")'), "utf-8")
    files.import_annotation(session, edited)
    assert doc.markup is not None and doc.markup.words[2].value("brow") == "4"
    assert doc.loaded is not None and doc.loaded.markup is doc.markup


def test_a_recording_with_a_transcript_beside_it_opens_in_recording_mode(tmp_path: Path) -> None:
    session, doc, replies = sync_session()
    audio = recording_wav(tmp_path, "fig6.wav")
    (tmp_path / "fig6.ruth").write_text(EXAMPLE.read_text("utf-8"), "utf-8")
    session.open(audio)
    assert replies[-1].error is None, replies[-1].error
    assert session.media.mode == "recording" and session.media.recording == audio.resolve()
    assert doc.loaded is not None and doc.loaded.schedule.audio == "fig6.wav"
    path = tmp_path / "fig6.ruthwb"
    files.save(session, path)
    again, again_doc, _ = sync_session()
    again.open(path)
    assert again.media.mode == "recording" and again_doc.loaded is not None
    assert again_doc.loaded.schedule == doc.loaded.schedule


def test_a_recording_without_a_transcript_says_what_to_do(tmp_path: Path) -> None:
    session, doc, _ = sync_session()
    said: list[str] = []
    doc.status_changed.connect(said.append)
    assert session.open(recording_wav(tmp_path)) is None
    assert "no transcript beside it (take1.ruth, .eaf, .TextGrid or .txt)" in said[-1]


def test_export_before_anything_is_loaded_is_refused_with_a_reason(tmp_path: Path) -> None:
    session, _, _ = sync_session()
    with pytest.raises(files.NothingToExport, match="no annotations to export"):
        files.export(session, tmp_path / "x.ruth")
    with pytest.raises(Exception, match="unknown kind of file"):
        files.export(session, tmp_path / "x.doc")
