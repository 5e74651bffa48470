"""The relative fit check on real and synthetic speech: right transcripts of several
speakers pass, wrong ones are refused with the word, its time and both scores, and
``--force`` aligns anyway and marks the words (calibration: benchmarks/align_fit.py)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from ruth_engine.align import AlignmentError, align
from ruth_engine.cli import main
from ruth_engine.markup.model import Markup, Word
from ruth_engine.schedule.io import load_schedule
from ruth_engine.speech.festival import FestivalProcess
from ruth_engine.speech.synthesize import synthesize

pytestmark = pytest.mark.festival

DATA = Path(__file__).resolve().parent.parent / "fixtures" / "recordings"
SENTENCE = "my father found a box of old letters in the attic"


def _speech(voice: str, festival: FestivalProcess, path: Path) -> Path:
    import soundfile

    from ruth_engine.markup.reader import parse_markup

    words = SENTENCE.split()
    text = " ".join(f'({w} ((accent "H*")))' if w in ("father", "letters") else f"({w})"
                    for w in words[:-1]) + f' ({words[-1]} ((tone "L-L%")))'
    speech = synthesize(parse_markup(f"({text})"), voice, festival)
    soundfile.write(path, speech.samples, speech.sample_rate_hz)
    return path


@pytest.mark.parametrize("voice", ["kal", "ked", "slt"])
def test_synthetic_voices_fit_and_a_changed_word_is_named(voice: str, festival: FestivalProcess,
                                                          tmp_path: Path) -> None:
    wav = _speech(voice, festival, tmp_path / f"{voice}.wav")
    utterance = align(wav, SENTENCE.split(), festival)
    assert [w.text for w in utterance.words] == SENTENCE.split()
    wrong = SENTENCE.replace("box", "table").split()
    with pytest.raises(AlignmentError) as caught:
        align(wav, wrong, festival)
    message = str(caught.value)
    assert re.search(r"word 5 'table' at \d\.\d\d-\d\.\d\d s scores -\d+\.\d per frame, the "
                     r"free phone loop -\d+\.\d over the same", message), message


@pytest.mark.parametrize("wav, right, wrong", [
    ("bobby.wav", "bobby ripped the ledger", "bobby ripped the table"),
    ("mary.wav", "mary rolled the barrel", "mary the barrel"),
    ("damon_set_test.wav", "damon fried the omelet", "damon fried the house omelet"),
])
def test_real_speakers_right_pass_wrong_refused(wav: str, right: str, wrong: str,
                                                festival: FestivalProcess) -> None:
    assert len(align(DATA / wav, right.split(), festival).words) == len(right.split())
    with pytest.raises(AlignmentError, match=rf"{wav}: the transcript does not fit"):
        align(DATA / wav, wrong.split(), festival)


@pytest.mark.parametrize("wrong, word, heard", [
    ("mary rolled a barrel", "word 3 'a' at", r"sounds like 'the' at \d\.\d\d-\d\.\d\d s, not 'a'"),
    ("mary rolled barrel", "word 2 'rolled' at", r"is followed by 'the'|"
                                                 r"word 3 'barrel' at .* is preceded by 'the'"),
])
def test_a_changed_or_dropped_function_word_is_caught_by_the_edit_grammar(
        wrong: str, word: str, heard: str, festival: FestivalProcess) -> None:
    # The phone loop passes both (a few frames of a reduced vowel); the grammar that
    # allows one edit of the transcript hears the speaker's "the".
    with pytest.raises(AlignmentError) as caught:
        align(DATA / "mary.wav", wrong.split(), festival)
    message = str(caught.value)
    assert re.search(heard, message), message
    assert word in message or "preceded" in message, message


def test_force_aligns_and_marks_the_word(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    args = ["align", str(DATA / "bobby.wav"), "--text", "Bobby rolled the ledger.", "-o", str(out)]
    assert main(args) == 2 and not out.exists()
    assert "--force aligns anyway" in capsys.readouterr().err
    assert main(args + ["--force"]) == 0
    err = capsys.readouterr().err
    assert re.search(r"ruth: warning: .*bobby\.wav: word 2 'rolled' does not fit at "
                     r"\d\.\d\d-\d\.\d\d s: scores", err), err
    schedule = load_schedule(out / "schedule.json")
    fits = [w.attr("fit") for w in schedule.words]
    assert fits[0] is None and fits[2:] == [None, None]
    assert fits[1] is not None and "phone loop" in fits[1]


def test_the_report_scores_every_word_against_the_loop(festival: FestivalProcess) -> None:
    from ruth_engine.align.aligner import align_checked
    from ruth_engine.audio import read_audio

    samples, rate = read_audio(DATA / "bobby.wav")
    markup = Markup(tuple(Word(w) for w in ("bobby", "ripped", "the", "ledger")))
    report = align_checked(samples, rate, markup, festival).fit
    assert report is not None and report.fits and report.loop is not None
    assert [w.word for w in report.words] == ["bobby", "ripped", "the", "ledger"]
    # Without the check (a coding whose words are all timed): no phone loop, no report,
    # the same words.
    unchecked = align_checked(samples, rate, markup, festival, force=True, check=False)
    assert unchecked.fit is None
    assert [w.text for w in unchecked.utterance.words] == [w.word for w in report.words]


def test_force_marks_a_word_the_edit_grammar_named(tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    args = ["align", str(DATA / "mary.wav"), "--text", "Mary rolled a barrel.", "-o", str(out),
            "--force"]
    assert main(args) == 0
    err = capsys.readouterr().err
    assert re.search(r"ruth: warning: .*mary\.wav: word 3 'a' does not fit at \d\.\d\d-\d\.\d\d "
                     r"s: sounds like 'the'", err), err
    fits = [w.attr("fit") for w in load_schedule(out / "schedule.json").words]
    assert fits[:2] == [None, None] and fits[3] is None
    assert fits[2] is not None and "sounds like 'the'" in fits[2]



def test_an_edit_the_phone_loop_heard_is_taken_at_the_milder_cost(
        festival: FestivalProcess) -> None:
    from ruth_engine.align.fit import FitThresholds

    # "the" -> "a" before a stressed word: the grammar's edit back to "the" gains too little
    # for the strict cost (1e-25) alone, enough for the milder one (1e-12), and the free
    # phone loop heard the 'dh' of "the" in its span.
    wrong = "bobby ripped a ledger".split()
    assert len(align(DATA / "bobby.wav", wrong, festival,
                     FitThresholds(edit_heard_penalty=None)).words) == 4
    with pytest.raises(AlignmentError) as caught:
        align(DATA / "bobby.wav", wrong, festival)
    assert re.search(r"word 3 'a' at .* sounds like 'the' .*; the free phone loop heard 'dh' "
                     r"there", str(caught.value)), str(caught.value)


def test_the_phone_loop_of_a_recording_is_decoded_once_for_several_transcripts(
        festival: FestivalProcess, monkeypatch: pytest.MonkeyPatch) -> None:
    from ruth_engine.align import loop

    decoded: list[int] = []
    real = loop.loop_phones

    def counted(samples: object) -> list[str]:
        decoded.append(1)
        return real(samples)  # type: ignore[arg-type]

    monkeypatch.setattr(loop, "loop_phones", counted)
    loop.forget_loops()
    assert len(align(DATA / "bobby.wav", "bobby ripped the ledger".split(), festival).words) == 4
    with pytest.raises(AlignmentError, match="phone loop"):
        align(DATA / "bobby.wav", "bobby rolled the ledger".split(), festival)
    assert len(decoded) == 1  # the second transcript was checked against the same loop
    loop.forget_loops()
    align(DATA / "bobby.wav", "bobby ripped the ledger".split(), festival)
    assert len(decoded) == 2


def test_a_phone_said_as_its_near_phone_is_not_a_word_added(festival: FestivalProcess,
                                                            tmp_path: Path) -> None:
    import subprocess

    # Festival's ked (text2wave, as benchmarks/align_fit.py's fresh set makes it): the model
    # and the free phone loop hear its 'dh' of "near the door" as 'v', and the release of
    # the 'k' of "book" before a pause as 'ih'; the edit grammar explained them by an "of"
    # before "the" and an "it" after "book", and refused this right transcript.
    text = "he put the book on a shelf near the door"
    (tmp_path / "text.txt").write_text(text + "\n")
    wav = tmp_path / "ked.wav"
    subprocess.run(["text2wave", "-eval", "(voice_ked_diphone)", str(tmp_path / "text.txt"),
                    "-o", str(wav)], check=True, capture_output=True)
    assert [w.text for w in align(wav, text.split(), festival).words] == text.split()
    for wrong in ("near door", "near the the door"):
        with pytest.raises(AlignmentError, match="does not fit"):
            align(wav, text.replace("near the door", wrong).split(), festival)


def test_a_sound_after_the_last_word_is_a_hesitation_not_a_function_word(
        festival: FestivalProcess) -> None:
    """Common Voice clip common_voice_en_22058266 (Mozilla Common Voice, CC0 1.0; as shipped
    in the Montreal Forced Aligner 3.4.3 sdist's tests/data/wav): "fire fox", one speaker,
    with a vowel-like sound after the last word. Without the grammar's hesitations the edit
    grammar heard "fox and" (the loop's 'ah' there) and refused this right transcript."""
    from ruth_engine.align.fit import FitThresholds

    wav = DATA / "common_voice_en_22058266.mp3"
    assert [w.text for w in align(wav, ["fire", "fox"], festival).words] == ["fire", "fox"]
    with pytest.raises(AlignmentError, match=r"word 2 'fox' at .* is followed by 'and'"):
        align(wav, ["fire", "fox"], festival, FitThresholds(filler_penalty=None))
    for wrong in (["fire", "the", "fox"], ["fire", "table"]):
        with pytest.raises(AlignmentError, match="does not fit"):
            align(wav, wrong, festival)
