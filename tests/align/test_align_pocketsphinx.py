"""Alignment of real recordings (praatio's examples, labelled by its authors) with
pocketsphinx, stress from Festival's lexicon."""

from __future__ import annotations

import statistics
from pathlib import Path

import numpy as np
import pytest
import soundfile

from ruth_engine.align import AlignmentError, align
from ruth_engine.align.evaluate import boundary_errors, read_reference
from ruth_engine.markup.reader import parse_markup
from ruth_engine.speech.festival import FestivalProcess
from ruth_engine.speech.synthesize import synthesize

pytestmark = pytest.mark.festival

DATA = Path(__file__).resolve().parent.parent / "fixtures" / "recordings"
CASES = [("bobby.wav", "bobby ripped the ledger", "bobby_phones.TextGrid", "phone"),
         ("mary.wav", "mary rolled the barrel", "mary.TextGrid", "phone"),
         ("damon_set_test.wav", "damon fried the omelet", "damon_set_test.TextGrid", "phons")]


def test_phone_boundaries_match_the_reference_labels(festival: FestivalProcess) -> None:
    errors: list[float] = []
    for wav, text, grid, tier in CASES:
        utterance = align(DATA / wav, text.split(), festival)
        assert [w.text for w in utterance.words] == text.split()
        errors += boundary_errors(read_reference(DATA / grid, tier), utterance.phones)
    assert len(errors) >= 40
    assert statistics.median(errors) <= 0.020
    assert sum(e <= 0.050 for e in errors) / len(errors) >= 0.8


def test_words_syllables_and_phones_are_consistent(festival: FestivalProcess) -> None:
    utt = align(DATA / "damon_set_test.wav", "Damon fried the omelet".split(), festival)
    assert [w.text for w in utt.words] == ["Damon", "fried", "the", "omelet"]
    assert [(s.word, s.stress) for s in utt.syllables] == [
        (0, 1), (0, 0), (1, 1), (2, 0), (3, 1), (3, 0)]
    assert utt.phones[0].start == 0.0 and utt.phones[-1].end == utt.duration
    assert all(a.end == b.start for a, b in zip(utt.phones, utt.phones[1:]))
    assert all(p.phone == p.phone.lower() and not p.phone[-1].isdigit() for p in utt.phones)
    for p in utt.phones:
        if p.word is None:
            assert p.phone == "pau" and p.syllable is None
        else:
            assert p.syllable is not None and utt.syllables[p.syllable].word == p.word


@pytest.mark.parametrize("wav,wrong", [
    ("bobby.wav", "mary rolled the barrel"),
    ("mary.wav", "mary potato the barrel"),
    ("damon_set_test.wav", "bobby ripped the barrel"),
    ("bobby.wav", "the cat sat on a mat in the sun today"),
])
def test_a_wrong_transcript_is_refused_with_numbers(festival: FestivalProcess, wav: str,
                                                    wrong: str) -> None:
    with pytest.raises(AlignmentError, match=r"the transcript does not fit the recording: "
                       r".*(per frame|no way to say its \d+ words in \d\.\d\d s)"):
        align(DATA / wav, wrong.split(), festival)


def test_a_refusal_of_telephone_band_speech_names_the_rate(festival: FestivalProcess,
                                                          tmp_path: Path) -> None:
    import soxr

    samples, rate = soundfile.read(DATA / "bobby.wav", dtype="float32")
    soundfile.write(tmp_path / "phone.wav", soxr.resample(samples, rate, 8000), 8000)
    wrong = "mary rolled the barrel".split()
    with pytest.raises(AlignmentError, match=r"sampled at 8000 Hz: it has no sound above "
                       r"4000 Hz.*--force aligns anyway"):
        align(tmp_path / "phone.wav", wrong, festival)
    with pytest.raises(AlignmentError) as at_own_rate:
        align(DATA / "bobby.wav", wrong, festival)
    assert "sampled at" not in str(at_own_rate.value)


def test_markup_rides_on_words_accent_on_a_later_stressed_syllable(
        festival: FestivalProcess, tmp_path: Path) -> None:
    """Real speech with "discovered" (stressed on its second syllable): Festival's."""
    said = parse_markup('((they) (discovered ((accent "H*") (brow "1+2*"))) '
                        '(it ((tone "L-L%"))))')
    speech = synthesize(said, festival=festival)
    soundfile.write(tmp_path / "s.wav", speech.samples, speech.sample_rate_hz)
    markup = parse_markup('((They) (discovered ((accent "L+H*") (brow "1+2*"))) '
                          '(it. ((tone "L-L%"))))')
    utt = align(tmp_path / "s.wav", markup, festival)
    syllables = utt.syllables_of(1)
    assert [utt.syllables[k].stress for k in syllables] == [0, 1, 0]
    assert utt.accented_syllable(1) == syllables[1]
    accent = [e for e in utt.events if e.label == "L+H*"][0]
    assert accent.time == utt.syllables[syllables[1]].vowel_mid
    assert [(e.label, e.syllable) for e in utt.events][-1] == ("L-L%", utt.syllables_of(2)[-1])
    # The synthesis and the alignment agree on where "discovered" is, within 40 ms.
    synth = speech.utterance.words[1]
    assert abs(utt.words[1].start - synth.start) < 0.04
    assert abs(utt.words[1].end - synth.end) < 0.04


def test_out_of_dictionary_words_are_pronounced_by_festival(festival: FestivalProcess,
                                                            tmp_path: Path) -> None:
    said = parse_markup('((the) (blorptang ((accent "H*"))) (sang ((tone "L-L%"))))')
    speech = synthesize(said, festival=festival)
    soundfile.write(tmp_path / "s.wav", speech.samples, speech.sample_rate_hz)
    utt = align(tmp_path / "s.wav", ["the", "blorptang", "sang"], festival)
    assert len(utt.syllables_of(1)) == 2
    assert np.isclose(utt.words[1].start, speech.utterance.words[1].start, atol=0.05)


def test_a_recording_aligns_the_same_whatever_was_aligned_before() -> None:
    """sphinx.run resets the front end before every pass: its noise estimate used to carry
    over from the audio decoded before (bobby scored -7.26 per frame aligned first, -7.47
    right after mary)."""
    from ruth_engine.align.aligner import resample
    from ruth_engine.align.sphinx import sphinx_align
    from ruth_engine.audio import read_audio

    def audio(name: str) -> np.ndarray:
        samples, rate = read_audio(DATA / name)
        return resample(samples, rate)

    def known(missing: list[str]) -> dict[str, str]:
        raise AssertionError(f"in pocketsphinx's dictionary: {missing}")

    bobby, mary = audio("bobby.wav"), audio("mary.wav")
    words = "bobby ripped the ledger".split()
    first = sphinx_align(bobby, words, known)
    other = sphinx_align(mary, "mary rolled the barrel".split(), known)
    again = sphinx_align(bobby, words, known)
    assert again == first
    assert other.frame_scores != first.frame_scores


def test_fast_speech_is_aligned_with_wider_beams() -> None:
    """pocketsphinx's default beams prune the only path of a transcript said fast: damon's
    sentence at twice its speed (Praat's overlap-add; as fast as MFA's test podcast, 5.4
    words a second) mostly has no path with them. sphinx_align then searches with WIDE_BEAMS
    and finds the words where the reference labels, at half their times, put them.

    Praat's overlap-add puts random pulses in unvoiced stretches, so each speeded-up copy
    differs: its random numbers are seeded, one copy a seed. Of seeds 0-19 the default beams
    found a path in 2 (8 and 11); the test asks for most of six, not all, so that a copy
    near the beams' edge on another CPU does not decide it."""
    import parselmouth
    from parselmouth.praat import call, run

    from ruth_engine.align import sphinx
    from ruth_engine.align.evaluate import read_reference

    def known(missing: list[str]) -> dict[str, str]:
        raise AssertionError(f"in pocketsphinx's dictionary: {missing}")

    sound = parselmouth.Sound(str(DATA / "damon_set_test.wav")).resample(sphinx.SAMPLE_RATE_HZ)
    words = "damon fried the omelet".split()
    said = [(a, b) for a, b, label in read_reference(DATA / "damon_set_test.TextGrid", "phons")
            if label.strip()]
    pruned = 0
    for seed in range(6):
        try:
            run(f"random_initializeWithSeedUnsafelyButPredictably ({seed})")
            fast = call(sound, "Lengthen (overlap-add)", 75, 600, 0.5)
        finally:
            run("random_initializeSafelyAndUnpredictably ()")
        samples = fast.values[0].astype(np.float32)

        plain = sphinx._decoder(True, False)
        plain.set_align_text(" ".join(words))
        sphinx.run(plain, sphinx.pcm_of(samples))
        pruned += plain.hyp() is None
        sphinx._decoders.clear()  # as sphinx_align does after a failed search

        aligned = sphinx.sphinx_align(samples, words, known)
        assert len(aligned.words) == 4, seed
        starts = [w.start for w in aligned.words]
        assert starts == sorted(starts), seed
        assert abs(aligned.words[0].start - said[0][0] * 0.5) < 0.05, seed
        assert abs(aligned.words[-1].end - said[-1][1] * 0.5) < 0.05, seed
    assert pruned >= 4  # the default beams alone would leave most copies unaligned
