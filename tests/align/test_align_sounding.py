"""The Praat aligner's fit check (ruth_engine/align/sounding.py): words over silence or
noise are refused by name, with the numbers; right words, voiced, pass. Synthetic signals
first (the check alone, on a timed utterance made here), then a real recording aligned by
Praat's aligner (calibration: benchmarks/align_praat_fit.py, docs/alignment.md)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import numpy.typing as npt
import pytest

from ruth_engine.align.sounding import sounding_report
from ruth_engine.timed import TimedPhone, TimedSyllable, TimedUtterance, TimedWord

RATE = 16000
DATA = Path(__file__).resolve().parent.parent / "fixtures" / "recordings"


def _vowel(seconds: float, f0: float = 120.0) -> npt.NDArray[np.float32]:
    """A voiced, vowel-like sound: a 120 Hz pulse train's first harmonics, amplitude 0.3."""
    t = np.arange(int(seconds * RATE)) / RATE
    wave = sum(np.sin(2 * np.pi * f0 * k * t) / k for k in range(1, 12))
    return np.asarray(0.3 * wave / np.max(np.abs(wave)), dtype=np.float32)


def _noise(seconds: float, rms: float, seed: int = 0) -> npt.NDArray[np.float32]:
    return np.random.default_rng(seed).normal(0.0, rms, int(seconds * RATE)).astype(np.float32)


def _utterance(words: list[tuple[str, float, float, str]], duration: float) -> TimedUtterance:
    """One syllable per word: (text, start, end, phones), the phones (separated by spaces)
    sharing the word's time evenly."""
    timed = tuple(TimedWord(text, a, b, 1) for text, a, b, _ in words)
    syllables = tuple(TimedSyllable(i, a, b, 1, None, a, b) for i, (_, a, b, _) in enumerate(words))
    phones = []
    for i, (_, a, b, names) in enumerate(words):
        step = (b - a) / len(names.split())
        phones += [TimedPhone(p, a + k * step, a + (k + 1) * step, i, i)
                   for k, p in enumerate(names.split())]
    return TimedUtterance(timed, syllables, tuple(phones), (), (), duration)


def _signal(*parts: npt.NDArray[np.float32]) -> npt.NDArray[np.float32]:
    """The parts one after the other, over a steady noise floor (rms 0.001)."""
    joined = np.concatenate(parts)
    return np.asarray(joined + _noise(len(joined) / RATE, 0.001, seed=9), dtype=np.float32)


def test_a_voiced_word_fits_and_a_word_over_the_silence_is_refused() -> None:
    samples = _signal(_noise(0.5, 0.0), _vowel(0.6), _noise(1.0, 0.0))
    utterance = _utterance([("ah", 0.5, 1.1, "aa"), ("oh", 1.3, 1.6, "ow")], 2.1)
    report = sounding_report(samples, RATE, utterance)
    first, second = report.words
    assert first.problem is None and first.doubt is None
    assert second.problem is not None and second.problem.startswith("lies over silence")
    assert re.search(r"its loudest is \d+\.\d dB above the recording's noise floor \(-?\d+\.\d "
                     r"dB; its speech reaches \d+\.\d dB\)", second.problem), second.problem
    assert report.problems == (f"word 2 'oh' at 1.30-1.60 s {second.problem}",)
    assert report.by_markup_word


def test_unvoiced_words_over_quiet_noise_are_refused_when_they_last_over_loud_noise_doubted(
        ) -> None:
    words = [("ah", 0.3, 0.8, "aa"), ("eh", 0.85, 1.2, "eh"), ("ih", 1.2, 1.6, "ih"),
             ("oh", 2.0, 2.5, "ow")]
    # Noise 25 dB below the vowel, far above the floor: never voiced, but as loud as a
    # speaker's whispered or creaky stretch can be: a doubt, however long.
    loud = _signal(_noise(0.3, 0.0), _vowel(0.5), _noise(1.2, 0.3 / 18, seed=1), _vowel(0.5))
    report = sounding_report(loud, RATE, _utterance(words, 2.5))
    assert [w.problem for w in report.words] == [None] * 4
    assert [w.doubt is None for w in report.words] == [True, False, False, True]
    assert "may lie over noise" in (report.words[1].doubt or "")
    assert "it and the unvoiced words next to it last 0.75 s" in (report.words[1].doubt or "")
    # Quiet noise (a few dB above the floor): refused where the words on it last.
    quiet = _signal(_noise(0.3, 0.0), _vowel(0.5), _noise(1.2, 0.0015, seed=2), _vowel(0.5))
    refused = sounding_report(quiet, RATE, _utterance(words, 2.5)).words
    assert [w.problem is None for w in refused] == [True, False, False, True]
    assert (refused[1].problem or "").startswith("lies over silence or quiet noise")
    # One short word on it is a doubt; on the loud noise, it passes.
    short = [("ah", 0.3, 0.8, "aa"), ("eh", 1.0, 1.12, "eh"), ("oh", 2.0, 2.5, "ow")]
    doubted = sounding_report(quiet, RATE, _utterance(short, 2.5)).words[1]
    assert doubted.problem is None and (doubted.doubt or "").startswith("may lie over silence")
    passed = sounding_report(loud, RATE, _utterance(short, 2.5)).words
    assert [w.problem or w.doubt for w in passed] == [None] * 3


def test_a_word_stretched_over_a_pause_is_refused_and_a_consonant_is_not_judged() -> None:
    samples = _signal(_noise(0.2, 0.0), _vowel(0.4), _noise(1.3, 0.0), _vowel(0.4))
    stretched = _utterance([("ah", 0.2, 1.9, "aa aa"), ("s", 1.9, 2.3, "s")], 2.3)
    first, second = sounding_report(samples, RATE, stretched).words
    assert first.problem is not None and first.problem.startswith("is stretched over a pause")
    assert re.search(r"1\.\d\d s of it, from 0\.[56]\d s, has no voiced", first.problem)
    assert second.problem is None  # no vowel: silence or noise may be an 's'
    shorter = _utterance([("ah", 0.2, 1.4, "aa aa"), ("oh", 1.9, 2.3, "ow")], 2.3)
    doubt = sounding_report(samples, RATE, shorter).words[0]
    assert doubt.problem is None and (doubt.doubt or "").startswith("may be stretched")


def test_a_recording_with_no_voicing_under_any_word_holds_no_speech() -> None:
    samples = _signal(_noise(2.0, 0.02, seed=3))
    report = sounding_report(samples, RATE, _utterance([("ah", 0.2, 0.5, "aa"),
                                                        ("oh", 0.6, 1.0, "ow")], 2.0))
    assert report.recording_problems and "seems to hold no speech" in report.recording_problems[0]
    assert all(w.problem is not None for w in report.words)


def _mary_with_a_pause(tmp_path: Path) -> Path:
    import soundfile

    samples, rate = soundfile.read(DATA / "mary.wav", dtype="float32")
    quiet = float(np.percentile(np.abs(samples), 5))
    pause = np.random.default_rng(0).normal(0.0, max(quiet, 1e-4), int(1.5 * rate))
    path = tmp_path / "mary_pause.wav"
    soundfile.write(path, np.concatenate([samples, pause, samples]).astype(np.float32), rate)
    return path


@pytest.mark.festival
def test_praat_aligned_words_over_a_pause_are_refused_and_forced_with_marks(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from ruth_engine.cli import main
    from ruth_engine.schedule.io import load_schedule

    out = tmp_path / "out"
    right = ["align", str(DATA / "mary.wav"), "--text", "Mary rolled the barrel.",
             "-o", str(out), "--aligner", "praat"]
    assert main(right) == 0
    assert "warning" not in capsys.readouterr().err
    wav = _mary_with_a_pause(tmp_path)
    # Four words the speaker never said, which Praat's aligner puts over the pause.
    text = "Mary rolled the barrel, bobby ripped the ledger, mary rolled the barrel."
    args = ["align", str(wav), "--text", text, "-o", str(tmp_path / "wrong"), "--aligner", "praat"]
    assert main(args) == 2 and not (tmp_path / "wrong").exists()
    err = capsys.readouterr().err
    assert re.search(r"mary_pause\.wav: the transcript does not fit the recording: word [5-8] "
                     r"'(bobby|ripped|the|ledger)' at \d\.\d\d-\d\.\d\d s lies over", err), err
    assert "no 10 ms frame of it is voiced" in err and "--force aligns anyway" in err
    assert main(args + ["--force"]) == 0
    err = capsys.readouterr().err
    assert re.search(r"ruth: warning: .*mary_pause\.wav: word [5-8] '(bobby|ripped|the|ledger)' "
                     r"does not fit at", err), err
    fits = [w.attr("fit") for w in load_schedule(tmp_path / "wrong" / "schedule.json").words]
    assert fits[:4] == [None] * 4 and fits[-4:] == [None] * 4
    assert any(f is not None and "voiced" in f for f in fits[4:8])


@pytest.mark.festival
def test_a_word_praat_gave_no_sound_is_refused_and_forced_with_a_mark(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    """Praat's word tier can hold a word with no phone (Italian's "premere" before
    praat.words_of): it stopped even --force with "got no sound"."""
    from ruth_engine.align import praat
    from ruth_engine.cli import main
    from ruth_engine.schedule.io import load_schedule

    real = praat.praat_words

    def losing_the(*args: object, **kwargs: object) -> list[praat.PraatWord]:
        words = real(*args, **kwargs)  # type: ignore[arg-type]
        return [praat.PraatWord(w.text, w.start, w.start, ()) if w.text.strip(",.") == "the"
                else w for w in words]

    monkeypatch.setattr(praat, "praat_words", losing_the)
    out = tmp_path / "out"
    args = ["align", str(DATA / "mary.wav"), "--text", "Mary rolled the barrel.", "-o", str(out),
            "--aligner", "praat"]
    assert main(args) == 2
    assert "word 3 'the' got no sound in the alignment (--force aligns anyway" in \
        capsys.readouterr().err
    assert main(args + ["--force"]) == 0
    err = capsys.readouterr().err
    assert re.search(r"warning: .*mary\.wav: word 3 'the' does not fit at \d\.\d\d-\d\.\d\d s: "
                     r"got no sound in Praat's alignment, and is kept 0\.01 s long", err), err
    words = load_schedule(out / "schedule.json").words
    assert [w.text for w in words] == ["Mary", "rolled", "the", "barrel"]
    assert words[2].end > words[2].start and words[2].attr("fit") is not None
    assert words[0].attr("fit") is None and words[3].attr("fit") is None


def test_a_phone_held_past_a_second_is_named_in_the_report() -> None:
    # praat_utterance refuses it; with --force it is aligned and the report names it.
    samples = _signal(_noise(0.2, 0.0), _vowel(1.3), _noise(0.2, 0.0))
    report = sounding_report(samples, RATE, _utterance([("ah", 0.2, 1.4, "aa")], 1.7))
    assert report.words[0].problem == "its phone 'aa' would last 1.20 s (at most 1.0 s is plausible)"
    short = sounding_report(samples, RATE, _utterance([("ah", 0.2, 1.1, "aa")], 1.7))
    assert short.words[0].problem is None
