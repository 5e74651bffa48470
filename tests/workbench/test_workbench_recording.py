"""Recording mode without Qt: a recording and its transcript are aligned once; an edit of
the annotations gives a new schedule on the same audio without aligning again (within
100 ms); Festival and the recording take turns on the same annotations; a transcript that
does not fit is reported, not raised. The last tests align a real recording."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from ruth_engine.align.text import text_markup
from ruth_engine.markup.model import Markup, Word
from workbench import files
from workbench.recording import RecordingSource
from workbench_fakes import figure6_markup
from recording_fakes import FakeAligner, recording_wav, sync_session

RECORDINGS = Path(__file__).resolve().parents[1] / "fixtures" / "recordings"


def test_an_edit_regenerates_the_schedule_without_aligning_or_reading_again(tmp_path: Path) -> None:
    session, doc, replies = sync_session()
    files.open_recording(session, recording_wav(tmp_path), figure6_markup())
    first = doc.loaded
    assert first is not None and replies[-1].error is None
    aligner = session.aligner
    assert isinstance(aligner, FakeAligner) and aligner.calls == 1
    brows = [a for a in first.schedule.actions if a.channel == "brow"]
    edit = files.with_attribute(figure6_markup(), 2, "brow", "4")
    started = time.perf_counter()
    doc.set_markup(edit)
    session.resynthesise()
    took = time.perf_counter() - started
    second = doc.loaded
    assert second is not None and second is not first
    assert aligner.calls == 1, "an annotation edit must not align again"
    assert second.samples is first.samples and second.pitch is first.pitch  # audio untouched
    assert [(w.start, w.end) for w in second.schedule.words] == \
        [(w.start, w.end) for w in first.schedule.words]
    assert [a.label for a in second.schedule.actions if a.channel == "brow"] != \
        [a.label for a in brows]
    assert took < 0.1, f"{took * 1000:.0f} ms from edit to schedule"


def test_festival_and_the_recording_take_turns_on_the_same_annotations(tmp_path: Path) -> None:
    session, doc, _ = sync_session()
    session.document.set_markup(figure6_markup())
    session.resynthesise()
    assert files.set_mode(session, "recording") is None  # no recording yet: said, not done
    assert session.media.mode == "festival"
    files.attach_recording(session, recording_wav(tmp_path))
    assert session.media.mode == "recording" and doc.loaded is not None
    assert doc.loaded.schedule.audio == "take1.wav" and doc.loaded.schedule.voice is None
    files.set_mode(session, "festival")
    assert doc.loaded.schedule.voice == "fake" and doc.markup == figure6_markup()
    files.set_mode(session, "recording")
    assert doc.loaded.schedule.audio == "take1.wav"
    assert session.aligner.calls == 1  # type: ignore[union-attr]


def test_a_plain_transcript_is_phrased_and_its_markup_kept(tmp_path: Path) -> None:
    session, doc, _ = sync_session()
    plain = text_markup("far greater than any similar object ever discovered.")
    files.open_recording(session, recording_wav(tmp_path), plain, plain=True)
    assert doc.loaded is not None and doc.loaded.markup is not None
    assert doc.loaded.markup.words[-1].value("tone") == "L-L%"
    assert doc.markup is not None and doc.markup.words[-1].value("tone") == "L-L%"


def test_a_transcript_that_does_not_fit_is_reported_on_the_status(tmp_path: Path) -> None:
    session, doc, replies = sync_session()
    said: list[str] = []
    doc.status_changed.connect(said.append)
    wrong = Markup((Word("mary"), Word("rolled")))
    files.open_recording(session, recording_wav(tmp_path), wrong)
    assert replies[-1].loaded is None
    assert said[-1] == "AlignmentError: take1.wav: the transcript does not fit the recording"


@pytest.mark.festival
def test_a_real_recording_is_aligned_once_and_edits_reuse_it() -> None:
    source = RecordingSource(RECORDINGS / "bobby.wav")
    markup = Markup((Word("bobby"), Word("ripped"), Word("the"), Word("ledger")))
    markup = files.with_attribute(markup, 0, "accent", "H*")
    markup = files.with_attribute(markup, 3, "tone", "L-L%")
    first = source.load(markup)
    assert source.alignments == 1 and len(first.schedule.words) == 4
    assert 0.0 <= first.schedule.words[0].start < first.schedule.words[0].end <= first.duration
    edited = files.with_attribute(files.with_attribute(markup, 1, "accent", "H*"), 1, "brow", "1+2")
    edited = files.with_attribute(edited, 2, "brow", None)
    started = time.perf_counter()
    second = source.load(files.with_attribute(edited, 1, "brow", "1+2*"))
    took = time.perf_counter() - started
    assert source.alignments == 1
    assert [(w.start, w.end) for w in second.schedule.words] == \
        [(w.start, w.end) for w in first.schedule.words]
    assert any(a.channel == "brow" for a in second.schedule.actions)
    assert took < 0.1, f"{took * 1000:.0f} ms"


@pytest.mark.festival
def test_a_real_transcript_that_does_not_fit_is_an_alignment_error() -> None:
    from ruth_engine.align import AlignmentError

    source = RecordingSource(RECORDINGS / "bobby.wav")
    with pytest.raises(AlignmentError, match="does not fit the recording"):
        source.load(text_markup("Mary rolled the barrel."), plain=True)
