"""Recording mode's alignment choice (issue 10, items 1 and 2): the language and aligner
from the document's settings, else its template's, saved in the .ruthwb; words the fit
check refuses are refused, or, where the coder chose to go on, aligned with a ``fit``
attribute in the schedule and a fit warning on the words tier (Qt-free; the window:
test_workbench_misfits_qt.py)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from ruth_engine.tiers.template import load_template
from workbench import files
from workbench.alignchoice import (ALIGNER_KEY, FORCE_KEY, LANGUAGE_KEY, AlignChoice,
                                   alignment_choice, set_alignment)
from workbench.docfile import WorkbenchFile, load_document, save_document
from workbench.recording import MisfitRefusal, RecordingSource
from workbench.validation import fit_warnings
from workbench_fakes import figure6_markup
from misfit_fakes import GERMAN, MISFIT, MisfitAligner, german_speech
from recording_fakes import recording_wav, sync_session


def test_settings_then_template_then_english() -> None:
    german = replace(load_template("ruth-coding"), language="German", aligner="praat")
    assert alignment_choice({}) == AlignChoice()
    assert AlignChoice().resolved() == ("sphinx", "English (America)")
    assert alignment_choice({}, german) == AlignChoice("German", "praat")
    assert alignment_choice({LANGUAGE_KEY: "french (france)"}, german) == \
        AlignChoice("French (France)", None)
    assert AlignChoice("French (France)").resolved() == ("praat", "French (France)")
    # a setting this workbench does not know is passed over, never a crash
    assert alignment_choice({LANGUAGE_KEY: "Klingon", ALIGNER_KEY: "mfa", FORCE_KEY: "yes"}) == \
        AlignChoice()


def test_the_choice_is_saved_in_the_document(tmp_path: Path) -> None:
    settings: dict[str, object] = {"pitch_floor_hz": 60.0}
    set_alignment(settings, AlignChoice("German", "praat", True))  # type: ignore[arg-type]
    path = tmp_path / "doc.ruthwb"
    save_document(WorkbenchFile(figure6_markup(), settings=settings), path)  # type: ignore[arg-type]
    again = load_document(path).settings
    assert alignment_choice(again) == AlignChoice("German", "praat", True)
    assert again["pitch_floor_hz"] == 60.0
    set_alignment(again, AlignChoice())
    assert LANGUAGE_KEY not in again and ALIGNER_KEY not in again and FORCE_KEY not in again


def test_the_session_aligns_in_the_chosen_language(tmp_path: Path) -> None:
    session, _document, replies = sync_session()
    aligner = MisfitAligner()
    session.aligner = aligner
    session.settings[LANGUAGE_KEY] = "German"
    session.settings[FORCE_KEY] = True
    files.open_recording(session, recording_wav(tmp_path), figure6_markup())
    assert replies[-1].loaded is not None
    assert aligner.asked[-1] == {"language": "German", "force": True}


def test_misfits_are_refused_then_marked_when_the_coder_goes_on(tmp_path: Path) -> None:
    aligner = MisfitAligner()
    source = RecordingSource(recording_wav(tmp_path), aligner)
    with pytest.raises(MisfitRefusal, match="does not fit the recording") as caught:
        source.load(figure6_markup())
    assert "the coder may go on with them marked" in str(caught.value)
    assert "--force" not in str(caught.value)
    assert source.misfits is caught.value.report
    source.use(AlignChoice(force=True))
    loaded = source.load(figure6_markup())
    assert source.alignments == 1  # going on reuses the alignment the check refused
    marked = [i for i, w in enumerate(loaded.schedule.words) if w.attr("fit") is not None]
    assert marked == [MISFIT]
    assert "86.0 worse" in (loaded.schedule.words[MISFIT].attr("fit") or "")
    assert loaded.markup is not None and all(
        a.name != "fit" for w in loaded.markup.words for a in w.attributes)  # not the coder's
    warnings = fit_warnings(loaded.schedule)
    assert len(warnings) == 1 and warnings[0].is_fit and warnings[0].is_note
    word = loaded.schedule.words[MISFIT]
    assert (warnings[0].tier, warnings[0].start, warnings[0].end) == ("words", word.start, word.end)
    assert "-90.0 per frame" in warnings[0].message and "the free phone loop -4.0" in warnings[0].message
    # a new language aligns again
    source.use(AlignChoice("German", force=True))
    source.load(figure6_markup())
    assert source.alignments == 2 and aligner.asked[-1]["language"] == "German"


def test_the_document_shows_the_warnings_with_the_speech(tmp_path: Path) -> None:
    session, document, replies = sync_session()
    session.aligner = MisfitAligner()
    files.open_recording(session, recording_wav(tmp_path), figure6_markup())
    assert replies[-1].loaded is None  # refused (said on the status; no tiers yet)
    assert session.recording is not None and session.recording.refusal is not None
    session.settings[FORCE_KEY] = True
    session.resynthesise()
    assert replies[-1].loaded is not None
    assert [(p.tier, p.is_fit) for p in document.problems] == [("words", True)]
    assert session.recording.refusal is None
    # an edit that keeps the words keeps the warning (the alignment is reused)
    session.resynthesise(files.with_attribute(figure6_markup(), 0, "accent", "H*"))
    assert [(p.tier, p.is_fit) for p in document.problems] == [("words", True)]
    assert session.recording.alignments == 1


def test_a_german_recording_aligns_with_praat_in_recording_mode(tmp_path: Path) -> None:
    """The real aligner: German speech (Praat's eSpeak, as tests/align/test_align_praat.py
    makes it), a document whose template says German, its words back one for one."""
    import soundfile

    from ruth_engine.align.text import text_markup

    samples, rate, reference = german_speech()
    audio = tmp_path / "nordwind.wav"
    soundfile.write(str(audio), samples, rate)
    session, document, replies = sync_session()
    session.aligner = None  # the engine's
    document.template = replace(document.template, language="German")
    markup = text_markup(GERMAN, "<typed>")
    files.open_recording(session, audio, markup, plain=True)
    assert replies[-1].error is None and document.loaded is not None
    words = document.loaded.schedule.words
    assert [w.text for w in words] == [w.text for w in markup.words]
    assert len(words) == len(reference) == 13
    # as tests/align/test_align_praat.py judges it: eSpeak's state in the process moves both
    # the reference and the alignment of a short word by 0.1 s or so from run to run
    errors = sorted(abs(w.start - r[0]) for w, r in zip(words, reference))
    assert errors[len(errors) // 2] < 0.05 and errors[-1] < 0.25, errors
    assert session.recording is not None and session.recording.choice.language == "German"
