"""Other languages: Praat's eSpeak-based aligner through parselmouth. The recordings are
made in the test by Praat's own SpeechSynthesizer (eSpeak), whose word TextGrid is the
reference: words must come back one for one, in order, covering the speech."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ruth_engine.align import AlignmentError
from ruth_engine.align.aligner import align_checked
from ruth_engine.align.languages import languages, resolve, stressed_syllable
from ruth_engine.align.praat import (IPA_TO_ARPABET, PraatPhone, arpabet, syllable_groups,
                                     words_of)
from ruth_engine.align.text import text_markup
from ruth_engine.cli import main
from ruth_engine.schedule.io import load_schedule
from ruth_engine.schedule.visemes import viseme_table
from espeak_speech import espeak_speech

GERMAN = "Der Nordwind und die Sonne stritten sich, wer von ihnen der Stärkere wäre."
SPANISH = "El viento del norte y el sol discutían sobre cuál de ellos era el más fuerte."
# eSpeak writes no IPA for the short vowel it puts between "p" and "r": Praat's own word tier
# ended "Prego" and "premere" there (0-40 ms words; Asterisk's Italian prompts, docs/alignment.md).
ITALIAN = "Prego premere il numero della conferenza."
# Two sentences: without the "." between them Praat's synthesis made no pause there and the
# words after it drifted by 100-280 ms.
FRENCH = "Votre mot de passe a été changé. Veuillez essayer de nouveau."


def test_every_listed_language_is_one_praat_takes() -> None:
    from parselmouth.praat import call

    assert len(languages()) >= 90 and "German" in languages()
    for name in languages():
        call("Create SpeechSynthesizer", name, "Male1")


def test_language_names_resolve_or_are_refused_with_the_choices() -> None:
    assert resolve("german") == "German" and resolve("Spanish (spain)") == "Spanish (Spain)"
    with pytest.raises(AlignmentError, match=r"ambiguous: one of Spanish \(Latin America\), "
                       r"Spanish \(Spain\)"):
        resolve("spanish")
    with pytest.raises(AlignmentError, match="not one eSpeak speaks"):
        resolve("klingon")
    assert [stressed_syllable(lang, 3) for lang in ("German", "Spanish (Spain)", "French (France)")] \
        == [0, 1, 2]


def test_each_phone_belongs_to_the_last_word_started_before_it() -> None:
    phones = [PraatPhone(label, arpabet(label), a, b)
              for label, a, b in [("p", 0.0, 0.05), ("r", 0.1, 0.15), ("ɛ", 0.15, 0.3),
                                  ("i", 0.4, 0.5), ("l", 0.5, 0.55)]]
    words = words_of([(0.0, "Prego"), (0.4, "il")], phones)
    assert [(w.text, w.start, w.end, len(w.phones)) for w in words] == \
        [("Prego", 0.0, 0.3, 3), ("il", 0.4, 0.55, 2)]


def test_ipa_maps_to_phones_with_visemes_and_syllables_form_at_vowels() -> None:
    _, phones = viseme_table()
    assert set(IPA_TO_ARPABET.values()) <= set(phones)
    for label in ("ʀ", "ç", "yː", "aɪ", "tʃ", "ɛ̃", "ˈa", "ʔ", "?"):
        assert arpabet(label) in phones
    assert [arpabet(x) for x in ("ç", "ʀ", "aɪ", "tʃ", "yː")] == ["hh", "r", "ay", "ch", "uw"]
    # "Nordwind": n ɔ ɐ d v ɪ n t -> two syllables, "v" opening the second.
    assert syllable_groups(["n", "ao", "ah", "d", "v", "ih", "n", "t"]) == [[0, 1, 2, 3], [4, 5, 6, 7]]
    assert syllable_groups(["s", "t"]) == [[0, 1]]


@pytest.mark.parametrize("text, language", [(GERMAN, "German"), (SPANISH, "Spanish (Spain)"),
                                                   (ITALIAN, "Italian"),
                                                   (FRENCH, "French (France)")])
def test_words_come_back_in_order_covering_the_speech(text: str, language: str) -> None:
    # Another voice and a slower rate than the aligner's own synthesis.
    samples, rate, reference = espeak_speech(text, language, "Female1", 140)
    aligned = align_checked(samples, rate, text_markup(text), aligner="praat",
                            language=language)
    assert aligned.fit is not None and not aligned.fit.problems and not aligned.fit.doubts
    utterance = aligned.utterance
    assert [w.text for w in utterance.words] == [w.strip(",.") for w in text.split()]
    starts = [w.start for w in utterance.words]
    assert starts == sorted(starts) and all(w.end - w.start > 0.1 for w in utterance.words)
    errors = [abs(a - b) for w, (s, e, _) in zip(utterance.words, reference)
              for a, b in ((w.start, s), (w.end, e))]
    assert np.median(errors) < 0.05 and max(errors) < 0.25, errors
    spoken = sum(e - s for s, e, _ in reference)
    covered = sum(w.end - w.start for w in utterance.words)
    assert abs(covered - spoken) < 0.15 * spoken
    assert all(s.stress in (0, 1) for s in utterance.syllables)
    assert sum(s.stress for s in utterance.syllables) == len(utterance.words)


def test_words_espeak_cannot_read_are_refused_by_name() -> None:
    """eSpeak's Japanese reads kana, not kanji: a transcript in kanji came out as 't', 'a'
    aligned to 0.1 ms with the speech left outside every word (Common Voice ja 24511055 in
    MFA's test data). It is refused, naming the word; the same words in kana align."""
    kana = "まっぴるま なのに キャンプの はずれの でんちゅうに"
    samples, rate, _ = espeak_speech(kana, "Japanese", "Female1", 140)
    with pytest.raises(AlignmentError, match=r"word 1 '真っ昼間なのにキャンプの外れの電柱に' has "
                                             r"\d+ letters, and eSpeak's Japanese reads it as"):
        align_checked(samples, rate, text_markup("真っ昼間なのにキャンプの外れの電柱に"),
                      aligner="praat", language="Japanese")
    utterance = align_checked(samples, rate, text_markup(kana), aligner="praat",
                              language="Japanese").utterance
    assert [w.text for w in utterance.words] == kana.split()
    assert all(w.end - w.start > 0.1 for w in utterance.words)


def test_ruth_align_language_and_languages(tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    import soundfile

    samples, rate, _ = espeak_speech(GERMAN, "German")
    wav = tmp_path / "nordwind.wav"
    soundfile.write(wav, samples, rate)
    assert main(["align", "--languages"]) == 0
    listed = capsys.readouterr().out.splitlines()
    assert "German" in listed and "Spanish (Spain)" in listed
    out = tmp_path / "out"
    assert main(["align", str(wav), "--text", GERMAN, "--language", "german", "-o", str(out)]) == 0
    schedule = load_schedule(out / "schedule.json")
    assert [w.text for w in schedule.words][:3] == ["Der", "Nordwind", "und"]
    assert {p.phone for p in schedule.phones} <= set(viseme_table()[1])
    assert main(["align", str(wav), "--text", GERMAN, "--language", "german",
                 "--aligner", "sphinx", "-o", str(tmp_path / "o2")]) == 2
    assert "pocketsphinx aligns English only" in capsys.readouterr().err
    assert main(["align", str(wav), "--text", "Der Nordwind", "--language", "klingon",
                 "-o", str(tmp_path / "o3")]) == 2
    assert not (tmp_path / "o2").exists() and not (tmp_path / "o3").exists()


def test_ruth_batch_language(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    import soundfile

    corpus = tmp_path / "corpus"
    corpus.mkdir()
    samples, rate, _ = espeak_speech(SPANISH, "Spanish (Spain)")
    soundfile.write(corpus / "viento.wav", samples, rate)
    (corpus / "viento.txt").write_text(SPANISH + "\n", "utf-8")
    out = tmp_path / "out"
    assert main(["batch", str(corpus), "-o", str(out), "--language", "nonsense"]) == 2
    assert "not one eSpeak speaks" in capsys.readouterr().err and not out.exists()
    assert main(["batch", str(corpus), "-o", str(out), "--jobs", "1",
                 "--language", "spanish (spain)"]) == 0
    schedule = load_schedule(out / "viento" / "schedule.json")
    assert [w.text for w in schedule.words] == [w.strip(",.") for w in SPANISH.split()]
    # Penultimate stress: "viento" is vi-EN-to -> two syllables here ("ie" is one nucleus).
    viento = [s for s in schedule.syllables if s.word == 1]
    assert [s.stress for s in viento] == [1, 0]


def test_a_pair_espeak_says_as_one_word_is_shared_out_among_the_transcripts_words() -> None:
    from ruth_engine.align.praat import PraatWord, unjoined

    def phone(label: str, start: float) -> PraatPhone:
        return PraatPhone(label, arpabet(label), start, round(start + 0.05, 6))

    # eSpeak's English says "in the" as one word: one interval on Praat's word tier.
    joined = PraatWord("in the", 0.5, 0.7, tuple(phone(p, 0.5 + 0.05 * k)
                                                for k, p in enumerate(["ɪ", "n", "ð", "ə"])))
    sat = PraatWord("sat", 0.2, 0.45, (phone("s", 0.2),))
    words = unjoined([sat, joined], ["sat", "in", "the"])
    assert [(w.text, w.start, w.end) for w in words] == [
        ("sat", 0.2, 0.45), ("in", 0.5, 0.6), ("the", 0.6, 0.7)]
    assert [p.label for p in words[1].phones] == ["ɪ", "n"]
    # Counts that do not come out are left for the caller to refuse.
    assert unjoined([sat, joined], ["sat", "in"]) == [sat, joined]


def test_english_with_in_the_aligns_through_praat() -> None:
    # It was refused: "Praat's aligner found 4 words where the transcript has 5".
    text = "we sat in the garden"
    samples, rate, _ = espeak_speech(text, "English (America)", "Female1", 140)
    aligned = align_checked(samples, rate, text_markup(text), aligner="praat",
                            language="English (America)")
    assert [w.text for w in aligned.utterance.words] == text.split()
    starts = [w.start for w in aligned.utterance.words]
    assert starts == sorted(starts) and all(w.end > w.start for w in aligned.utterance.words)
