"""Recording mode without Qt: a recording and its transcript are aligned once; an edit of
the annotations gives a new schedule on the same audio without aligning again (within
100 ms); Festival and the recording take turns on the same annotations; a transcript that
does not fit is reported, not raised. The last tests align a real recording."""

from __future__ import annotations

import shutil
import time
from pathlib import Path

import pytest

from ruth_engine.align.text import text_markup
from ruth_engine.audio import read_audio
from ruth_engine.markup.model import Markup, Word
from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier, TierSet
from ruth_engine.tiers.textgrid import load_textgrid, save_textgrid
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


def bobby_coding(folder: Path) -> tuple[Path, TierSet]:
    """bobby.wav and a coding beside it (bobby.TextGrid) whose words are all timed but
    relabelled "mary rolled the barrel", a transcript the aligner refuses on this
    recording, with an H* on the first word and L-L% at the end."""
    audio = folder / "bobby.wav"
    shutil.copy(RECORDINGS / "bobby.wav", audio)
    coding = load_textgrid(RECORDINGS / "bobby_words.TextGrid")
    words = coding.interval_tier("word")
    assert words is not None
    coding = TierSet(coding.xmin, coding.xmax, (
        IntervalTier("word", tuple(Interval(w.start, w.end, label) for w, label in
                                   zip(words.items, ["mary", "rolled", "the", "barrel"]))),
        PointTier("tones", (Point(0.2011, "H*"), Point(words.items[-1].end, "L-L%")))))
    save_textgrid(coding, folder / "bobby.TextGrid")
    return audio, coding


@pytest.mark.festival
def test_a_coding_the_aligner_refuses_opens_on_its_recording_at_its_coded_times(tmp_path: Path) -> None:
    from ruth_engine.align import AlignmentError
    from workbench.edits import MoveBoundary

    audio, coding = bobby_coding(tmp_path)
    coded = coding.interval_tier("word")
    assert coded is not None
    with pytest.raises(AlignmentError, match="does not fit the recording"):  # as a transcript
        RecordingSource(audio).load(Markup(tuple(Word(w.label) for w in coded.items)))
    session, doc, replies = sync_session()
    session.aligner = None  # the real one: pocketsphinx
    files.open_path(session, tmp_path / "bobby.TextGrid")
    assert replies[-1].error is None and doc.loaded is not None and not doc.speech_problems
    source = session.recording
    assert source is not None and session.media.mode == "recording"
    assert source.how == "aligned+kept" and source.alignments == 1  # no fit check: kept
    samples, rate = read_audio(audio)
    assert doc.loaded.sample_rate_hz == rate and len(doc.loaded.samples) == len(samples)
    schedule = doc.loaded.schedule
    assert schedule.audio == "bobby.wav" and [w.text for w in schedule.words] == \
        ["mary", "rolled", "the", "barrel"]
    assert [(w.start, w.end) for w in schedule.words] == [(w.start, w.end) for w in coded.items]
    for k, word in enumerate(schedule.words):  # the aligner's phones, inside the coded words
        inside = [p for p in schedule.phones if p.word == k]
        assert inside and inside[0].start == word.start and inside[-1].end == word.end
    assert [s.accent for s in schedule.syllables if s.word == 0][0] == "H*"
    faces = [doc.face_at(t) for t in (0.03, 0.1, 0.3, 0.5, 0.7, 0.9)]
    assert len({repr(f) for f in faces}) == len(faces)  # the face moves with the speech
    assert doc.coded and doc.tiers is not None
    assert doc.tiers.interval_tier("words").items == coded.items  # type: ignore[union-attr]
    # An edit: the boundary after "mary" moved 20 ms; the phones follow, nothing is aligned.
    t = coded.items[0].end
    assert doc.edit(MoveBoundary(("words",), t, t + 0.02, ("phones",)))
    session.resynthesise()
    assert replies[-1].error is None and source.alignments == 1 and source.how == "coded"
    moved = doc.loaded.schedule
    assert moved.words[0].end == t + 0.02 and moved.words[1].start == t + 0.02
    assert [p for p in moved.phones if p.word == 0][-1].end == t + 0.02
    assert doc.tiers.interval_tier("words").items[0].end == t + 0.02  # type: ignore[union-attr]


@pytest.mark.festival
def test_a_coding_with_timed_words_and_phones_opens_without_the_aligner(tmp_path: Path) -> None:
    """mary.TextGrid (hand-labelled words and IPA phones) beside mary.wav."""
    for name in ("mary.wav", "mary.TextGrid"):
        shutil.copy(RECORDINGS / name, tmp_path / name)

    def no_aligner(*args: object, **kwargs: object) -> None:
        raise AssertionError("the aligner ran, but the coding had every time")
    session, doc, replies = sync_session()
    session.aligner = no_aligner  # type: ignore[assignment]
    files.open_path(session, tmp_path / "mary.TextGrid")
    assert replies[-1].error is None and doc.loaded is not None
    assert session.recording is not None and session.recording.how == "coded"
    words = load_textgrid(RECORDINGS / "mary.TextGrid").interval_tier("word")
    assert words is not None
    assert [(w.start, w.end) for w in doc.loaded.schedule.words] == \
        [(w.start, w.end) for w in words.items]


@pytest.mark.festival
def test_a_schedule_of_ruth_align_opens_on_its_recording_at_its_times(tmp_path: Path) -> None:
    """`ruth align`'s schedule.json (recorded speech: no voice) beside the recording it names
    opens in recording mode with its times kept, not as Festival's speech (it did: the
    status said "times of Festival's synthesised speech", and an edit re-synthesised it)."""
    from ruth_engine.cli import main
    from ruth_engine.schedule.io import load_schedule

    out = tmp_path / "aligned"
    # a wrong word, aligned with --force: its fit mark must come along too
    assert main(["align", str(RECORDINGS / "bobby.wav"), "--text", "bobby rolled the ledger",
                 "--force", "-o", str(out)]) == 0
    aligned = load_schedule(out / "schedule.json")
    assert aligned.voice is None
    marked = [w.text for w in aligned.words if w.attr("fit")]
    assert marked

    def no_aligner(*args: object, **kwargs: object) -> None:
        raise AssertionError("the aligner ran, but the schedule had every time")
    session, doc, replies = sync_session()
    session.aligner = no_aligner  # type: ignore[assignment]
    session.open(out / "schedule.json")
    assert replies[-1].error is None and doc.loaded is not None
    assert session.recording is not None and session.recording.path == (out / "bobby.wav").resolve()
    assert doc.keep_times and "Festival" not in doc.times
    assert [(w.text, w.start, w.end) for w in doc.loaded.schedule.words] == \
        [(w.text, w.start, w.end) for w in aligned.words]
    assert [w.text for w in doc.loaded.schedule.words if w.attr("fit")] == marked


def test_a_coding_imported_in_recording_mode_is_timed_as_opened(tmp_path: Path) -> None:
    """File ▸ Import of a coding whose words are all timed (but not those the recording was
    opened with, nor ones the fake aligner's fit check takes): its words are the coder's,
    timed without the fit check; a relabel typed in the window is checked."""
    from workbench.edits import Relabel

    session, doc, replies = sync_session()
    files.open_recording(session, recording_wav(tmp_path), figure6_markup())
    assert doc.tiers is not None and doc.coded
    words = doc.tiers.interval_tier("words")
    assert words is not None
    relabelled = doc.tiers.with_tier(IntervalTier("words", tuple(
        Interval(w.start, w.end, f"w{k}") for k, w in enumerate(words.items))))
    save_textgrid(relabelled, tmp_path / "other.TextGrid")
    files.import_annotation(session, tmp_path / "other.TextGrid")
    assert replies[-1].error is None and doc.loaded is not None and not doc.speech_problems
    assert [(w.text, w.start, w.end) for w in doc.loaded.schedule.words] == \
        [(f"w{k}", w.start, w.end) for k, w in enumerate(words.items)]
    assert doc.edit(Relabel("words", 1, "elephant"))  # typed: the fit check refuses it
    session.resynthesise()
    assert replies[-1].error is not None and "does not fit" in replies[-1].error
    assert doc.speech_problems


@pytest.mark.festival
def test_a_coding_the_aligner_cannot_align_at_all_still_opens_on_its_coded_words(tmp_path: Path) -> None:
    from ruth_engine.align import AlignmentError

    def refusing(*args: object, **kwargs: object) -> None:
        raise AlignmentError("bobby.wav: cannot align")
    _, coding = bobby_coding(tmp_path)
    coded = coding.interval_tier("word")
    assert coded is not None
    session, doc, replies = sync_session()
    session.aligner = refusing  # type: ignore[assignment]
    files.open_path(session, tmp_path / "bobby.TextGrid")
    assert replies[-1].error is None and doc.loaded is not None and not doc.speech_problems
    assert session.recording is not None and session.recording.how == "spread"
    schedule = doc.loaded.schedule
    assert [(w.start, w.end) for w in schedule.words] == [(w.start, w.end) for w in coded.items]
    assert [p.phone for p in schedule.phones if p.word == 3] == ["b", "ae", "r", "ax", "l"]
