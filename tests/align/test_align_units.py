"""The pieces of alignment that need neither pocketsphinx nor Festival."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from ruth_engine.align.errors import AlignmentError
from ruth_engine.align.fit import FitThresholds, assess_fit, check_fit
from ruth_engine.align.lexicon import LexSyllable, parse_entry, sphinx_phones
from ruth_engine.align.prosody import with_prosody
from ruth_engine.align.sphinx import SphinxAlignment, SphinxPhone, SphinxWord
from ruth_engine.align.build import bare_utterance
from ruth_engine.align.syllables import syllable_of_phones
from ruth_engine.align.text import text_markup, with_pause_tones
from ruth_engine.markup.model import Markup, Word
from ruth_engine.markup.reader import parse_markup
from ruth_engine.speech.festival import FestivalProcess

DISCOVERED = parse_entry('("discovered" nil (((d ih) 0) ((s k ah) 1) ((v er d) 0)))')


def test_lexicon_entry_gives_syllables_with_stress() -> None:
    assert DISCOVERED == (LexSyllable(("d", "ih"), 0), LexSyllable(("s", "k", "ah"), 1),
                          LexSyllable(("v", "er", "d"), 0))
    omelet = parse_entry('("omelet" nil (((aa m) 1) ((l ax t) 0)))')
    assert sphinx_phones(omelet) == "AA M L AH T"


class _CountingLexicon:
    """Stands for a Festival child: answers ``lex.lookup`` calls and counts the words asked."""

    def __init__(self) -> None:
        self.started = 1
        self.asked: list[str] = []

    def request(self, call: str, timeout_s: float = 30.0) -> list[list[str]]:
        import re

        words = re.findall(r'\(lex\.lookup "([^"]+)"', call)
        self.asked += words
        return [["LEX", w, f'("{w}" nil (((d ih) 0) ((s k ah) 1)))'] for w in words]


def test_a_childs_pronunciations_are_asked_for_once_and_again_from_a_new_child() -> None:
    from ruth_engine.align.lexicon import lookup

    festival = _CountingLexicon()
    first = lookup(["bobby", "ledger", "bobby"], festival)  # type: ignore[arg-type]
    assert festival.asked == ["bobby", "ledger"]
    again = lookup(["ledger", "the"], festival)  # type: ignore[arg-type]
    assert festival.asked == ["bobby", "ledger", "the"]  # only the new word
    assert again["ledger"] == first["ledger"] and set(again) == {"ledger", "the"}
    festival.started = 2  # Festival was started anew (after a failure): it is asked again
    lookup(["bobby"], festival)  # type: ignore[arg-type]
    assert festival.asked[-1] == "bobby"


def test_phones_map_onto_syllables_when_counts_match_or_not() -> None:
    assert syllable_of_phones("d ih s k ah v er d".split(), DISCOVERED) == [0, 0, 1, 1, 1, 2, 2, 2]
    # An alternate pronunciation without the final d, and with an extra schwa.
    assert syllable_of_phones("d ih s k ah v er".split(), DISCOVERED) == [0, 0, 1, 1, 1, 2, 2]
    assert syllable_of_phones("d ah ih s k ah v er d".split(), DISCOVERED) == [0, 0, 0, 1, 1, 1, 2, 2, 2]


def _phones(spec: list[tuple[str, float, float, int | None]]) -> tuple[SphinxPhone, ...]:
    return tuple(SphinxPhone(p, s, e, w) for p, s, e, w in spec)


# "they discovered it", by hand: a pause, then the words.
ALIGNMENT = SphinxAlignment(
    words=(SphinxWord(0, 0.1, 0.3, -700, 20), SphinxWord(1, 0.3, 0.9, -500, 60),
           SphinxWord(2, 1.3, 1.5, -200, 20)),
    phones=_phones([("pau", 0.0, 0.1, None), ("dh", 0.1, 0.2, 0), ("ey", 0.2, 0.3, 0),
                    ("d", 0.3, 0.35, 1), ("ih", 0.35, 0.4, 1), ("s", 0.4, 0.5, 1),
                    ("k", 0.5, 0.55, 1), ("ah", 0.55, 0.7, 1), ("v", 0.7, 0.75, 1),
                    ("er", 0.75, 0.9, 1), ("pau", 0.9, 1.3, None), ("ih", 1.3, 1.4, 2),
                    ("t", 1.4, 1.5, 2)]),
    score_per_frame=-8.0, fillers=True)
LEXICON = {"they": parse_entry('("they" nil (((dh ey) 1)))'), "discovered": DISCOVERED,
           "it": parse_entry('("it" nil (((ih t) 1)))')}


def _bare():  # type: ignore[no-untyped-def]
    return bare_utterance(["They", "discovered", "it."], [0, 1, 2], ["they", "discovered", "it"],
                          ALIGNMENT, LEXICON, 1.6)


def test_bare_utterance_has_syllables_stress_and_pauses() -> None:
    utt = _bare()
    assert [(s.word, s.stress) for s in utt.syllables] == [(0, 1), (1, 0), (1, 1), (1, 0), (2, 1)]
    assert utt.syllables[2].vowel_start == 0.55 and utt.syllables[2].vowel_end == 0.7
    assert utt.phones[0].phone == "pau" and utt.phones[0].word is None
    assert utt.phones[-1].phone == "pau" and utt.phones[-1].end == 1.6
    assert [p.phone for p in utt.phones if p.word is not None][:3] == ["dh", "ey", "d"]
    assert all(a.end == b.start for a, b in zip(utt.phones, utt.phones[1:]))


def test_accent_goes_to_the_stressed_syllable_after_the_first() -> None:
    markup = parse_markup('((they) (discovered ((accent "H*"))) (it ((tone "L-L%"))))')
    utt = with_prosody(markup, _bare())
    assert utt.accented_syllable(1) == 2  # "dis-COV-ered": the word's second syllable
    assert [(e.label, e.syllable, e.time) for e in utt.events] == [
        ("H*", 2, 0.625), ("L-L%", 4, 1.5)]
    assert [w.break_index for w in utt.words] == [1, 1, 4]


def test_initial_boundary_tone_and_phrase_accent_breaks() -> None:
    markup = parse_markup('((they ((tone "%H"))) (discovered ((accent "H*") (tone "L-"))) (it))')
    utt = with_prosody(markup, _bare())
    assert ("%H", 0, 0.1) in [(e.label, e.syllable, e.time) for e in utt.events]
    assert [w.break_index for w in utt.words] == [1, 3, 4]


def test_plain_text_phrases_by_punctuation_and_pauses() -> None:
    markup = text_markup("Well, they discovered it? Yes")
    assert [(w.text, w.value("tone")) for w in markup.words] == [
        ("Well", "L-"), ("they", None), ("discovered", None), ("it", "H-H%"), ("Yes", "L-L%")]
    assert all(w.value("accent") is None for w in markup.words)
    paused = with_pause_tones(text_markup("they discovered it"), _bare())
    assert [w.value("tone") for w in paused.words] == [None, "L-", "L-L%"]


def _with_scores(alignment: SphinxAlignment, scores: list[float]) -> SphinxAlignment:
    words = tuple(SphinxWord(w.index, w.start, w.end, w.score, w.frames, f)
                  for w, f in zip(alignment.words, (10, 30, 130)))
    return SphinxAlignment(words, alignment.phones, alignment.score_per_frame,
                           alignment.fillers, tuple(scores))


def test_fit_is_judged_against_the_phone_loop_per_word_and_utterance() -> None:
    # 160 frames; words at frames 10-29, 30-89, 130-149 (as ALIGNMENT's times, 10 ms each).
    loop = _with_scores(ALIGNMENT, [-20.0] * 160)  # a voice the model fits badly
    same = _with_scores(ALIGNMENT, [-21.0] * 160)  # the transcript: about as good
    report = assess_fit(same, loop, ["they", "discovered", "it"])
    assert report.fits and report.loop == -20.0 and report.score == -21.0
    assert [w.relative for w in report.words] == [-1.0, -1.0, -1.0]
    check_fit(report, "x.wav")
    # "discovered" explains its 60 frames 70 worse per frame than the loop does.
    bad = [-21.0] * 30 + [-90.0] * 60 + [-21.0] * 70
    report = assess_fit(_with_scores(ALIGNMENT, bad), loop, ["they", "discovered", "it"])
    assert [w.index for w in report.misfits] == [1]
    with pytest.raises(AlignmentError, match=r"x\.wav: the transcript does not fit the "
                       r"recording: the recording scores -46\.9 per frame with the transcript, "
                       r"-20\.0 with the free phone loop: 26\.9 worse .*; word 2 'discovered' "
                       r"at 0\.30-0\.90 s scores -90\.0 per frame, the free phone loop -20\.0 "
                       r"over the same 0\.60 s: 70\.0 worse \(limit 65\)"):
        check_fit(report, "x.wav")


def test_without_a_loop_the_absolute_limits_stand_in() -> None:
    report = assess_fit(_with_scores(ALIGNMENT, [-25.0] * 160), None, ["they", "discovered", "it"])
    assert report.loop is None and not report.fits
    assert "no phone loop could be decoded" in report.problems[0]


def test_an_alignment_without_the_fit_check_must_be_forced() -> None:
    from ruth_engine.align.aligner import align_checked

    markup = Markup((Word("they"),))
    with pytest.raises(AlignmentError, match="without the fit check must be forced"):
        align_checked(np.zeros(1600, dtype=np.float32), 16000, markup, check=False)


def test_a_word_squeezed_into_its_fewest_frames_that_scores_badly_is_named() -> None:
    loop = _with_scores(ALIGNMENT, [-20.0] * 160)

    def squeezed(worse: float) -> SphinxAlignment:
        scores = [-20.0] * 10 + [-20.0 - worse] * 20 + [-20.0] * 130
        al = _with_scores(ALIGNMENT, scores)
        first = replace(al.words[0], min_frames=20)  # 20 frames: one per HMM state
        return replace(al, words=(first,) + al.words[1:])

    # 24 worse per frame: under the word limits (55 per frame, 500 in all: 480), but squeezed
    # (a limit of 20 for a squeezed word here; the calibrated default is 30).
    limits = FitThresholds(squeezed_word=-20.0)
    report = assess_fit(squeezed(24.0), loop, ["they", "discovered", "it"], limits)
    assert [w.index for w in report.misfits] == [0]
    assert "squeezed into 0.20 s" in (report.misfits[0].problem or "")
    assert assess_fit(squeezed(10.0), loop, ["they", "discovered", "it"], limits).fits
    assert assess_fit(squeezed(24.0), loop, ["they", "discovered", "it"]).fits


def test_the_edit_grammar_names_each_edit_on_the_word_it_concerns() -> None:
    from ruth_engine.align.edits import _differences, alternatives, edit_words
    from ruth_engine.align.fit import with_edits
    from ruth_engine.align.sphinx import Said

    assert set(alternatives("the")) == {"a", "an"} and alternatives("ledger") == ()
    assert {"a", "an", "of", "ledger"} <= set(edit_words(["the", "ledger"]))
    words = ["they", "discovered", "the", "it"]

    def said(*heard: str) -> list[Said]:
        return [Said(w, 0.1 * k, 0.1 * k + 0.1) for k, w in enumerate(heard)]

    assert _differences(words, said(*words)) == []
    changed = _differences(words, said("they", "discovered", "a", "it"))
    assert [e.index for e in changed] == [2]
    assert "sounds like 'a' at 0.20-0.30 s, not 'the'" in changed[0].message
    left_out = _differences(words, said("they", "discovered", "it"))
    assert [e.index for e in left_out] == [2] and "is not heard" in left_out[0].message
    added = _differences(words, said("the", "they", "discovered", "the", "it"))
    assert [e.index for e in added] == [0] and "preceded by 'the' at 0.00-0.10 s" in added[0].message
    at_end = _differences(words, said(*words, "of"))
    assert [e.index for e in at_end] == [3] and "followed by 'of'" in at_end[0].message
    # On the report: the word's problem, so the transcript does not fit.
    loop = _with_scores(ALIGNMENT, [-20.0] * 160)
    report = assess_fit(_with_scores(ALIGNMENT, [-21.0] * 160), loop, ["they", "discovered", "it"])
    marked = with_edits(report, [(1, "sounds like 'a'")])
    assert report.fits and not marked.fits and [w.index for w in marked.misfits] == [1]
    assert "word 2 'discovered' at 0.30-0.90 s sounds like 'a'" in marked.problems[0]


def test_an_edit_at_the_milder_cost_stands_only_where_the_phone_loop_heard_it() -> None:
    from ruth_engine.align.edits import _corroborated, _differences
    from ruth_engine.align.sphinx import Said

    words = ["mary", "rolled", "a", "barrel"]
    # The loop heard 'ih' at the very start (a breath), then "... dh ah b ... ih" (its
    # phones are one-phone words; pauses have no word).
    loop = SphinxAlignment((), _phones([("pau", 0.0, 0.05, None), ("ih", 0.05, 0.1, 0),
                                        ("dh", 0.93, 0.97, 1), ("ah", 0.97, 1.03, 2),
                                        ("b", 1.03, 1.1, 3), ("ih", 1.5, 1.6, 4)]),
                           -10.0, True)
    spoken = {"the": {"DH", "AH", "IY"}, "is": {"IH", "Z"}, "to": {"T", "AH", "UW"},
              "at": {"AE", "T"}}

    def edit(*said: Said) -> str | None:
        heard = _differences(words, [Said("mary", 0.1, 0.4), Said("rolled", 0.4, 0.9),
                                     *said, Said("barrel", 1.03, 1.5)])
        assert len(heard) == 1
        return _corroborated(heard[0], loop, spoken, 1.6)

    assert edit(Said("the", 0.93, 1.03)) == "'dh' 'ah'"  # "a" -> "the": the loop heard both
    assert edit() == ""  # "a" left out: a word left out needs no corroboration
    # "to" (its reduced vowel AH): any vowel the loop heard near its span counts.
    assert edit(Said("to", 1.45, 1.52)) == "'ih'"
    assert edit(Said("at", 0.93, 1.03)) is None  # neither 'ae' nor 't' was heard
    # A word added at the very start (it begins in the padding around the recording): not
    # corroborated, though the loop heard its 'ih' there.
    start = _differences(words, [Said("is", 0.0, 0.05), Said("mary", 0.1, 0.4),
                                 Said("rolled", 0.4, 0.9), Said("a", 0.93, 1.03),
                                 Said("barrel", 1.03, 1.5)])
    assert [e.index for e in start] == [0] and _corroborated(start[0], loop, spoken, 1.6) is None


def test_one_phone_that_fits_badly_where_the_loop_heard_it_does_not_refuse_a_word() -> None:
    # A right word can fit the model far worse than the loop in one phone that the loop heard
    # too (a triphone whose states the voice does not match: slt's 'uw' of "school" after
    # 'k', 1100 worse than the loop's 'uw' after 'b'); a wrong word fits badly in more than
    # one, or in a phone stretched where the loop heard others.
    framed = replace(ALIGNMENT, phones=tuple(
        replace(p, first_frame=round(p.start * 100), frames=round((p.end - p.start) * 100))
        for p in ALIGNMENT.phones))
    loop = _with_scores(framed, [-20.0] * 160)  # the loop heard the same phones
    words = ["they", "discovered", "it"]
    limits = FitThresholds(utterance=-10.0)  # the word limits alone (the clip is short)

    def scored(bad: list[tuple[int, int]]) -> SphinxAlignment:
        scores = [-20.0] * 160
        for a, b in bad:  # 60 worse per frame over these frames
            scores[a:b] = [-80.0] * (b - a)
        return _with_scores(framed, scores)

    # 'ah' of "discovered" (frames 55-69): 900 worse in all, 15 per frame over the word.
    one = scored([(55, 70)])
    report = assess_fit(one, loop, words, limits)
    assert report.fits and report.words[1].relative == -15.0
    # Judged whole (as before, and as a word of fewer phones is), 900 is over the limit.
    assert [w.index for w in assess_fit(one, loop, words,
                                        replace(limits, spread_min_phones=99)).misfits] == [1]
    # The loop heard two phones where the transcript has one 'ah': judged whole.
    split = tuple(q for p in framed.phones for q in (
        [replace(p, phone="l", end=0.63, frames=8),
         replace(p, phone="ah", start=0.63, first_frame=63, frames=7)] if p.phone == "ah" else [p]))
    other = _with_scores(replace(framed, phones=split), [-20.0] * 160)
    assert [w.index for w in assess_fit(one, other, words, limits).misfits] == [1]
    # 'ah' and 'er' (frames 75-89): 900 worse without its worst phone.
    report = assess_fit(scored([(55, 70), (75, 90)]), loop, words, limits)
    assert [w.index for w in report.misfits] == [1]
    assert "900 without its worst phone" in (report.misfits[0].problem or "")


def test_a_phone_the_loop_heard_as_a_near_phone_of_the_transcripts_corroborates_no_word() -> None:
    from ruth_engine.align.edits import (NEAR_PHONES, _accent_only, _corroborated,
                                         _differences)
    from ruth_engine.align.sphinx import Said

    assert "V" in NEAR_PHONES["DH"] and "F" in NEAR_PHONES["TH"] and "T" in NEAR_PHONES["D"]
    assert "K" not in NEAR_PHONES["P"] and "N" not in NEAR_PHONES["L"]  # two features apart
    assert "AH" in NEAR_PHONES["R"] and "IH" in NEAR_PHONES["K"] and "IH" not in NEAR_PHONES["D"]
    assert "T" in NEAR_PHONES["PAU"] and "AE" in NEAR_PHONES["AY"] and "IY" not in NEAR_PHONES["AW"]
    # ked's "... near the door": the transcript's 'dh' (after 'r'), where the loop heard
    # 'eh' 'v' and then the transcript's own 'ah'; the grammar adds "of" (ah v) before "the".
    words = ["near", "the", "door"]
    transcript = SphinxAlignment((), _phones([
        ("n", 0.0, 0.05, 0), ("ih", 0.05, 0.13, 0), ("r", 0.13, 0.21, 0), ("dh", 0.21, 0.29, 1),
        ("ah", 0.29, 0.34, 1), ("d", 0.34, 0.43, 2), ("ao", 0.43, 0.62, 2), ("r", 0.62, 0.69, 2),
        ("pau", 0.69, 0.8, None)]), -10.0, True)
    loop = SphinxAlignment((), _phones([
        ("n", 0.0, 0.05, 0), ("iy", 0.05, 0.13, 1), ("er", 0.13, 0.19, 2), ("eh", 0.19, 0.22, 3),
        ("v", 0.22, 0.27, 4), ("ah", 0.27, 0.34, 5), ("d", 0.34, 0.42, 6), ("ao", 0.42, 0.62, 7),
        ("pau", 0.62, 0.8, None)]), -9.0, True)
    spoken = {"of": {"AH", "V"}, "to": {"T", "AH", "UW"}}
    near_of = _differences(words, [Said("near", 0.0, 0.19), Said("of", 0.19, 0.26),
                                   Said("the", 0.26, 0.34), Said("door", 0.34, 0.69)])
    assert [e.added for e in near_of] == [True]
    # Without the transcript's alignment, as before: the loop heard 'v' 'ah' of "of".
    assert _corroborated(near_of[0], loop, spoken, 0.8) == "'v' 'ah'"
    # With it: 'v' over the transcript's 'dh', 'ah' over its own 'ah', the vowels over its
    # 'r': the transcript's phones, so nothing of "of"; and to the strict grammar an accent.
    assert _corroborated(near_of[0], loop, spoken, 0.8, transcript) is None
    assert _accent_only(near_of[0], loop, spoken, transcript)
    # A word the transcript lacks stays corroborated: "to" where the loop heard 't' over the
    # transcript's 'ih' (no near phone of it), and the strict grammar's edit stands.
    heard_t = SphinxAlignment((), _phones([("t", 0.06, 0.1, 0)]), -9.0, True)
    near_to = _differences(words, [Said("near", 0.0, 0.05), Said("to", 0.05, 0.13),
                                   Said("the", 0.21, 0.34), Said("door", 0.34, 0.69)])
    assert _corroborated(near_to[0], heard_t, spoken, 0.8, transcript) == "'t'"
    assert not _accent_only(near_to[0], heard_t, spoken, transcript)
    # A changed word shares phones with the transcript's: the loop's 'ah' over the
    # transcript's own 'ah' of "the" still corroborates "to" in its place (only a word
    # added is judged so by its own phones).
    changed = _differences(words, [Said("near", 0.0, 0.21), Said("to", 0.21, 0.34),
                                   Said("door", 0.34, 0.69)])
    assert [e.added for e in changed] == [False]
    assert changed[0].replaced == ("the",)
    assert _corroborated(changed[0], loop, spoken, 0.8, transcript) == "'ah'"
    # So it is judged where the transcript's word's phones are not known (above); where
    # they are, a phone both words have corroborates the change only where the loop heard
    # none of the transcript's word's own phones there: 'ah' of "the" and "to", with the
    # loop's 'v' (no 'dh') still does; with a 'dh' heard there, it does not.
    spoken_the = {**spoken, "the": {"DH", "AH"}}
    assert _corroborated(changed[0], loop, spoken_the, 0.8, transcript) == "'ah'"
    heard_dh = SphinxAlignment((), _phones([("dh", 0.21, 0.27, 0), ("ah", 0.27, 0.34, 1)]),
                               -9.0, True)
    assert _corroborated(changed[0], heard_dh, spoken_the, 0.8, transcript) is None


def test_a_changed_word_is_corroborated_by_what_tells_it_from_the_transcripts() -> None:
    """multilingual_ipa_us_5 of MFA's test set, a right transcript: "was" said as the
    grammar's "is", the loop heard its 'z', which both words have, and its 'w'; the change
    was corroborated by the 'z' and the transcript refused. Now: a phone only the new word
    has ("is": 'ih') corroborates it; a shared phone only where the loop heard none of the
    transcript's word's own ("was": 'w', 'aa', 'ah')."""
    from ruth_engine.align.edits import _corroborated, _differences
    from ruth_engine.align.sphinx import Said

    words = ["it", "was", "here"]
    changed = _differences(words, [Said("it", 0.0, 0.1), Said("is", 0.1, 0.3),
                                   Said("here", 0.3, 0.6)])
    spoken = {"is": {"IH", "Z"}, "was": {"W", "AA", "AH", "Z"}}

    def loop(*heard: tuple[str, float, float]) -> SphinxAlignment:
        return SphinxAlignment((), _phones([(p, a, b, k) for k, (p, a, b) in enumerate(heard)]),
                               -9.0, True)

    assert _corroborated(changed[0], loop(("w", 0.1, 0.16), ("z", 0.2, 0.3)), spoken, 0.8) is None
    assert _corroborated(changed[0], loop(("z", 0.2, 0.3)), spoken, 0.8) == "'z'"
    assert _corroborated(changed[0], loop(("w", 0.1, 0.16), ("ih", 0.16, 0.2),
                                          ("z", 0.2, 0.3)), spoken, 0.8) == "'ih'"


def test_a_word_with_an_apostrophe_festival_cannot_say_is_its_stem_or_its_letters() -> None:
    import re

    from ruth_engine.align.lexicon import lookup

    class Festival:  # Festival's lexicon: nothing for a word with an apostrophe it lacks
        started = 1

        def request(self, call: str, timeout_s: float = 30.0) -> list[list[str]]:
            entries = {"beauty": "(((b y uw) 1) ((t iy) 0))", "rose": "(((r ow z) 1))",
                       "light": "(((l ay t) 1))", "feedst": "(((f iy d s t) 1))"}
            words = re.findall(r'\(lex\.lookup "([^"]+)"', call)
            return [["LEX", w, f'("{w}" nil {entries.get(w, "nil")})'] for w in words]

    said = lookup(["beauty's", "rose's", "light's", "feed'st"], Festival())  # type: ignore[arg-type]
    assert sphinx_phones(said["beauty's"]) == "B Y UW T IY Z"
    assert [s.stress for s in said["beauty's"]] == [1, 0]
    assert sphinx_phones(said["rose's"]) == "R OW Z IH Z" and len(said["rose's"]) == 2
    assert sphinx_phones(said["light's"]) == "L AY T S"
    assert sphinx_phones(said["feed'st"]) == "F IY D S T"
    with pytest.raises(Exception, match="no pronunciation for \\[\"o'zzz\"\\]"):
        lookup(["o'zzz"], Festival())  # type: ignore[arg-type]


def test_a_hesitation_the_edit_grammar_hears_is_no_edit_of_the_transcript() -> None:
    from ruth_engine.align.edits import (FILLER_PREFIX, FILLERS, _differences, _grammar,
                                         _spoken, _with_fillers)
    from ruth_engine.align.sphinx import Said

    words = ["montreal", "forced", "aligner"]
    fillers = [t for t in _grammar(words, 1e-12, 1e-8)
               if len(t) == 4 and t[3].startswith(FILLER_PREFIX)]
    # Every filler, at every state (before, between and after the words), at its own cost.
    assert sorted((t[0], t[3]) for t in fillers) == sorted(
        (i, FILLER_PREFIX + f) for i in range(len(words) + 1) for f in FILLERS)
    assert {t[2] for t in fillers} == {1e-8}
    assert not [t for t in _grammar(words, 1e-12) if len(t) == 4 and t[3].startswith(FILLER_PREFIX)]
    # An "um" between two words is no word added; an "a" there is.
    heard = [Said("montreal", 0.1, 0.6), Said(FILLER_PREFIX + "um", 0.6, 1.1),
             Said("forced", 1.1, 1.5), Said("aligner", 1.5, 2.0)]
    assert _differences(words, _spoken(heard) or []) == []
    added = _differences(words, _spoken(heard[:1] + [Said("a", 0.6, 1.1)] + heard[2:]) or [])
    assert [e.index for e in added] == [1] and "preceded by 'a'" in added[0].message
    assert _spoken(None) is None
    # The fillers are said by their own phones; other words are asked of the lexicon.
    asked: list[list[str]] = []
    said = _with_fillers(lambda missing: asked.append(missing)
                         or {w: "L EH JH ER" for w in missing})
    assert said([FILLER_PREFIX + "um", "ledger"]) == {FILLER_PREFIX + "um": "AH AH AH M M",
                                                       "ledger": "L EH JH ER"}
    # At least 150 ms each (five phones of three 10 ms states): longer than a reduced "a".
    assert all(len(phones.split()) == 5 for phones in FILLERS.values())
    assert asked == [["ledger"]]


def test_a_hesitation_of_the_transcript_may_last_any_time_and_is_not_judged_as_a_word() -> None:
    # "uh" held for 1.5 s and scoring far below the loop: a hesitation lasts as long and is
    # as unlike the model's vowel as the speaker makes it (MFA's mfa_uh.flac: 1.24 s).
    phones = _phones([("pau", 0.0, 0.1, None), ("dh", 0.1, 0.2, 0), ("ey", 0.2, 0.3, 0),
                      ("ah", 0.3, 1.8, 1), ("ih", 1.8, 1.9, 2), ("t", 1.9, 2.0, 2)])
    phones = tuple(replace(p, first_frame=int(round(p.start * 100)),
                           frames=int(round((p.end - p.start) * 100))) for p in phones)
    words = (SphinxWord(0, 0.1, 0.3, 0, 20, 10), SphinxWord(1, 0.3, 1.8, 0, 150, 30),
             SphinxWord(2, 1.8, 2.0, 0, 20, 180))
    scores = [-20.0] * 30 + [-40.0] * 150 + [-20.0] * 20
    alignment = SphinxAlignment(words, phones, -30.0, True, tuple(scores))
    loop = SphinxAlignment((), (), -20.0, True, tuple([-20.0] * 200))
    held = assess_fit(alignment, loop, ["they", "uh", "it"])
    assert held.words[1].problem is None and held.words[1].doubt is None
    assert not [p for p in held.recording_problems + held.doubts if "would last" in p]
    # The same phone as a word of the language: far below the loop, and held long enough to
    # doubt (1-3.5 s: a drawn-out sound, MFA's mfa_creaky.flac, or a word the transcript
    # lacks); past 3.5 s (here 1.2 s), refused.
    word = assess_fit(alignment, loop, ["they", "a", "it"])
    assert word.words[1].problem is not None and "3000 worse in all" in word.words[1].problem
    assert word.recording_doubts == ("phone 'ah' of 'a' would last 1.50 s (at most 1.0 s is "
                                     "plausible)",)
    assert not [p for p in word.recording_problems if "would last" in p]
    strict = assess_fit(alignment, loop, ["they", "a", "it"], FitThresholds(longest_phone_s=1.2))
    assert [p for p in strict.recording_problems
            if p == "phone 'ah' of 'a' would last 1.50 s (at most 1.2 s is plausible)"]
    judged = assess_fit(alignment, loop, ["they", "uh", "it"],
                        FitThresholds(judge_hesitations=True))
    assert judged.words[1].problem is not None


def test_a_word_or_recording_a_little_past_a_limit_is_doubted_not_refused() -> None:
    loop = _with_scores(ALIGNMENT, [-20.0] * 160)

    def worse_in_all(total: float) -> SphinxAlignment:  # "discovered": 60 frames
        return _with_scores(ALIGNMENT, [-20.0] * 30 + [-20.0 + total / 60] * 60 + [-20.0] * 70)

    words = ["they", "discovered", "it"]
    # 550 worse in all: 500-600, a doubt; the recording (160 frames) 3.4 worse per frame:
    # 3-5, a doubt too.
    doubted = assess_fit(worse_in_all(-550.0), loop, words)
    assert doubted.fits and [w.index for w in doubted.doubtful] == [1]
    assert doubted.doubts == (
        "the recording scores -23.4 per frame with the transcript, -20.0 with the free phone "
        "loop: 3.4 worse (a transcript that fits is at most 3 worse)",
        "word 2 'discovered' at 0.30-0.90 s scores -29.2 per frame, the free phone loop -20.0 "
        "over the same 0.60 s: 550 worse in all (limit 500)")
    # 850 worse in all: refused, and the recording (5.3 worse) too.
    refused = assess_fit(worse_in_all(-850.0), loop, words)
    assert not refused.fits and not refused.doubts
    assert "at most 5 worse" in refused.problems[0] and "(limit 600)" in refused.problems[1]
    below = assess_fit(worse_in_all(-450.0), loop, words, FitThresholds(doubt_utterance=-4))
    assert not below.doubts


def test_a_doubted_word_is_marked_and_warned_of_though_the_transcript_is_aligned() -> None:
    from typing import Any, cast

    from ruth_engine.align.aligner import Aligned
    from ruth_engine.align.command import FIT_ATTRIBUTE, marked_misfits
    from ruth_engine.align.fit import with_edits

    loop = _with_scores(ALIGNMENT, [-20.0] * 160)
    report = assess_fit(_with_scores(ALIGNMENT, [-21.0] * 160), loop, ["they", "discovered", "it"])
    report = with_edits(report, [], [(2, "is followed by 'a' at 1.50-2.30 s, though it lasts "
                                        "0.80 s")])
    assert report.fits and report.doubts and not report.problems
    markup = Markup((Word("they"), Word("discovered"), Word("it")))
    marked, warnings = marked_misfits(markup, Aligned(cast(Any, None), report), "x.wav")
    assert warnings == ["x.wav: word 3 'it' may not fit at 1.30-1.50 s: is followed by 'a' at "
                        "1.50-2.30 s, though it lasts 0.80 s"]
    fits = [w.value(FIT_ATTRIBUTE) for w in marked.words]
    assert fits[:2] == [None, None] and (fits[2] or "").startswith("may not fit at 1.30-1.50 s")


def test_a_word_the_lexicon_lacks_is_said_as_its_parts_where_they_are_lexicon_words() -> None:
    """Festival's letter-to-sound rules read "aligner" with the 'g' of its spelling; a word
    the lexicon lacks that is a lexicon word with an ending, or two run together, is said
    as its parts. A word with no such parts keeps the rules' reading."""
    import re

    from ruth_engine.align.lexicon import lookup

    lexicon = {"align": "(((ax) 0) ((l ay n) 1))", "bake": "(((b ey k) 1))",
               "run": "(((r ah n) 1))", "over": "(((ow) 1) ((v er) 0))",
               "watch": "(((w aa ch) 1))", "kiss": "(((k ih s) 1))",
               "pat": "(((p ae t) 1))", "more": "(((m ao r) 1))", "no": "(((n ow) 1))"}
    rules = {"aligner": "(((ax) 0) ((l ay g) 1) ((n er) 0))", "baker": "(((b ae) 1) ((k er) 0))",
             "runner": "(((r ah) 1) ((n er) 0))", "overwatch": "(((ow v er w aa ch) 1))",
             "kisses": "(((k ih) 1) ((s ax s) 0))", "patted": "(((p ae) 1) ((t d) 0))",
             "moreno": "(((m ax) 0) ((r ey) 1) ((n ow) 0))", "zorbs": "(((z ao r b z) 1))"}

    class Festival:
        started = 1

        def request(self, call: str, timeout_s: float = 30.0) -> list[list[str]]:
            out = []
            for w in re.findall(r'\(lex\.lookup "([^"]+)" nil\)', call):  # rules if need be
                out.append(["LEX", w, f'("{w}" nil {lexicon.get(w) or rules.get(w, "nil")})',
                            "lexicon" if w in lexicon else "rules"])
            for w in re.findall(r'\(car \(lex\.lookup_all "([^"]+)"\)\)', call):  # lexicon only
                out.append(["LEX", w, f'("{w}" nil {lexicon[w]})' if w in lexicon else "nil"])
            return out

    said = lookup(list(rules), Festival())  # type: ignore[arg-type]
    assert sphinx_phones(said["aligner"]) == "AH L AY N ER"
    assert [s.stress for s in said["aligner"]] == [0, 1, 0]
    assert sphinx_phones(said["baker"]) == "B EY K ER"  # a lost 'e' (not "bak")
    assert sphinx_phones(said["runner"]) == "R AH N ER"  # a doubled consonant
    assert sphinx_phones(said["overwatch"]) == "OW V ER W AA CH"
    assert sphinx_phones(said["kisses"]) == "K IH S IH Z" and len(said["kisses"]) == 2
    assert sphinx_phones(said["patted"]) == "P AE T IH D"
    assert sphinx_phones(said["moreno"]) == "M AH R EY N OW"  # "no" is too short a word
    assert sphinx_phones(said["zorbs"]) == "Z AO R B Z"  # "zorb" is no lexicon word


@pytest.mark.festival
def test_festival_says_aligner_as_align_and_er(festival: FestivalProcess) -> None:
    from ruth_engine.align.lexicon import lookup

    said = lookup(["aligner", "the", "overwatch"], festival)
    assert sphinx_phones(said["aligner"]) == "AH L AY N ER"
    assert sphinx_phones(said["overwatch"]) == "OW V ER W AA CH"
    assert sphinx_phones(said["the"]) == "DH AH"


def test_a_vowel_heard_over_the_transcripts_own_hesitation_corroborates_no_word() -> None:
    """MFA's crossword reader, a right transcript "... but um but ...": a drawn-out "um"
    (the transcript's 'ah' 0.7 s) heard by the loop as 'ao' 'iy'; the grammar put "on" in
    its first half, the loop's 'ao' corroborated it and the transcript was refused. A
    hesitation's vowel varies: a vowel heard over it is the hesitation's, so it
    corroborates no added word and the strict grammar's "on" is an accent, not a word."""
    from ruth_engine.align.edits import _accent_only, _corroborated, _differences, _hesitant
    from ruth_engine.align.sphinx import Said

    words = ["but", "um", "but"]
    assert _hesitant(words) == frozenset({1})
    transcript = SphinxAlignment((), _phones([
        ("b", 0.0, 0.05, 0), ("ah", 0.05, 0.1, 0), ("t", 0.1, 0.2, 0), ("ah", 0.2, 0.9, 1),
        ("m", 0.9, 1.0, 1), ("b", 1.0, 1.05, 2), ("ah", 1.05, 1.1, 2), ("t", 1.1, 1.2, 2)]),
        -10.0, True)
    loop = SphinxAlignment((), _phones([("ao", 0.21, 0.6, 0), ("iy", 0.6, 0.98, 1)]), -9.0, True)
    on = _differences(words, [Said("but", 0.0, 0.2), Said("on", 0.21, 0.6),
                              Said("um", 0.6, 1.0), Said("but", 1.0, 1.2)])
    spoken = {"on": {"AA", "AO", "N"}}
    assert _corroborated(on[0], loop, spoken, 1.3, transcript) == "'ao'"  # as before
    assert _corroborated(on[0], loop, spoken, 1.3, transcript, _hesitant(words)) is None
    assert _accent_only(on[0], loop, spoken, transcript, _hesitant(words))
    # Over a word that is no hesitation the same 'ao' still corroborates "on".
    plain = ["but", "mum", "but"]
    assert _corroborated(on[0], loop, spoken, 1.3, transcript, _hesitant(plain)) == "'ao'"
    assert not _accent_only(on[0], loop, spoken, transcript, _hesitant(plain))
