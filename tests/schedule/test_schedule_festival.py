"""Schedules from the real Festival: the paper's Figure 6 and markups exercising smiles,
frown batons, blinks and words stressed after their first syllable (issue 2's checks).

Syllable timings, vowels and accents are read from the schedule itself (phones, syllables)
and from the timed utterance, so the checks hold for whatever durations a voice gives.
"""

from __future__ import annotations

import shutil
from functools import lru_cache

import pytest

from ruth_engine.markup.reader import parse_markup
from ruth_engine.schedule.derive import derive_schedule
from ruth_engine.schedule.model import Action, Phone, Schedule, Syllable
from ruth_engine.schedule.rules import default_rules
from ruth_engine.schedule.visemes import viseme_classes
from ruth_engine.speech.synthesize import synthesize
from ruth_engine.timed import TimedSyllable, TimedUtterance

if shutil.which("festival") is None:
    pytest.skip("Festival is not installed (`make setup` installs it)", allow_module_level=True)

pytestmark = pytest.mark.festival

VOWELS = frozenset("aa ae ah ao aw ax axr ay eh el em en er ey ih iy ow oy uh uw".split())
DIPHTHONGS = frozenset({"ay", "aw", "ey", "oy", "ow"})

FIGURE6 = """\
((far ((register "HL") (accent "L+H*") (jog "TR")))
 (greater ((accent "!H*") (tone "H-") (jog)))
 (than ((register "HL-H") (brow "1+2")))
 (any ())
 (similar ((accent "L+H*") (jog "D*")))
 (object ((accent "!H*") (tone "L-") (brow)))
 (ever ((register "L") (accent "L+H*") (jog "U*")))
 (discovered ((accent "L+!H*") (tone "L-L%"))))
"""
FAR, GREATER, THAN, ANY, SIMILAR, OBJECT, EVER, DISCOVERED = range(8)

SMILES = """\
((we ((smile "S")))
 (are ())
 (very ((accent "H*")))
 (happy ((accent "H*") (tone "L-") (smile)))
 (and ())
 (so ((accent "H*") (smile "S*")))
 (proud ((accent "H*") (tone "L-L%"))))
"""

FROWN = """\
((it ())
 (rained ((accent "H*") (tone "L-")))
 (another ((accent "H*") (brow "4*")))
 (day ((accent "!H*") (tone "L-L%"))))
"""

STRESS_LATE = """\
((we ())
 (talked ((accent "H*")))
 (about ((accent "H*") (brow "4*") (tone "L-")))
 (it ())
 (tomorrow ((accent "L+H*") (jog "D*") (tone "L-L%"))))
"""

BLINK = """\
((the ())
 (yellow ((accent "H*") (blink)))
 (banana ((accent "H*") (brow "1+2*")))
 (is ())
 (ripe ((accent "!H*") (tone "L-L%"))))
"""


@lru_cache(maxsize=None)
def speak(markup: str, voice: str) -> tuple[Schedule, TimedUtterance]:
    parsed = parse_markup(markup)
    speech = synthesize(parsed, voice)
    schedule = derive_schedule(parsed, speech.utterance, "speech.wav", voice=speech.voice)
    return schedule, speech.utterance


def syllables_of(schedule: Schedule, word: int) -> list[Syllable]:
    return [s for s in schedule.syllables if s.word == word]


def accented(schedule: Schedule, word: int) -> Syllable:
    found = [s for s in syllables_of(schedule, word) if s.accent is not None]
    assert len(found) == 1, (schedule.words[word].text, syllables_of(schedule, word))
    return found[0]


def timed_accented(utt: TimedUtterance, word: int) -> TimedSyllable:
    index = utt.accented_syllable(word)
    assert index is not None, utt.words[word]
    return utt.syllables[index]


def vowel_of(schedule: Schedule, syllable: Syllable) -> Phone:
    """The vowel phone of a syllable, found in the schedule's own phone list."""
    found = [p for p in schedule.phones
             if p.word == syllable.word and p.phone in VOWELS
             and syllable.start - 1e-9 <= p.start and p.end <= syllable.end + 1e-9]
    assert found, syllable
    return found[0]


def actions(schedule: Schedule, channel: str, kind: str) -> list[Action]:
    return [a for a in schedule.actions if a.channel == channel and a.kind == kind]


def one(schedule: Schedule, channel: str, kind: str, label: str) -> Action:
    found = [a for a in actions(schedule, channel, kind) if a.label == label]
    assert len(found) == 1, schedule.actions
    return found[0]


def assert_sound(schedule: Schedule) -> None:
    """What every schedule must hold: monotone times, a viseme per phone, visemes
    covering the phones, actions in order inside the audio."""
    eps = 1e-9
    spans = [(p.start, p.end) for p in schedule.phones]
    assert spans[0][0] == pytest.approx(0.0, abs=1e-6)
    for (s0, e0), (s1, e1) in zip(spans, spans[1:]):
        assert s0 <= e0 <= s1 + eps and s1 <= e1
    # Festival's label times are single-precision: the last phone may end 1e-7 s after
    # the waveform does.
    assert spans[-1][1] <= schedule.duration + 1e-6
    timed: list[tuple[float, float]] = [(w.start, w.end) for w in schedule.words]
    timed_syls = [(s.start, s.end) for s in schedule.syllables]
    for items in (timed, timed_syls):
        for (a0, a1), (b0, _) in zip(items, items[1:]):
            assert a0 <= a1 <= b0 + eps
    for s in schedule.syllables:
        assert s.start <= s.vowel_mid <= s.end
        assert s.stress in (0, 1)
    for w, word in enumerate(schedule.words):
        syls = syllables_of(schedule, w)
        assert syls, word
        assert syls[0].start == pytest.approx(word.start) and syls[-1].end == pytest.approx(word.end)
    for phrase in schedule.phrases:
        assert phrase.start == schedule.words[phrase.first_word].start
        assert phrase.end == schedule.words[phrase.last_word].end
    assert all(p.phone != "pau" or p.word is None for p in schedule.phones)
    # One viseme per phone, two per diphthong, contiguous over exactly the phones' time.
    expected = [p.phone for p in schedule.phones for _ in range(2 if p.phone in DIPHTHONGS else 1)]
    assert [v.phone for v in schedule.visemes] == expected
    classes = set(viseme_classes())
    assert all(v.viseme in classes for v in schedule.visemes)
    visemes = iter(schedule.visemes)
    for p in schedule.phones:
        parts = [next(visemes) for _ in range(2 if p.phone in DIPHTHONGS else 1)]
        assert parts[0].start == pytest.approx(p.start) and parts[-1].end == pytest.approx(p.end)
    for a in schedule.actions:
        assert 0.0 <= a.start <= a.peak_start <= a.peak_end <= a.end <= schedule.duration, a
    for t in schedule.tones:
        assert 0.0 <= t.time <= schedule.duration


# -- Figure 6 -------------------------------------------------------------------------

VOICES = ["kal", "ked", "slt"]


@pytest.fixture(params=VOICES)
def figure6(request: pytest.FixtureRequest) -> tuple[Schedule, TimedUtterance]:
    return speak(FIGURE6, request.param)


def test_figure6_is_sound(figure6: tuple[Schedule, TimedUtterance]) -> None:
    schedule, _ = figure6
    assert_sound(schedule)
    assert [w.text for w in schedule.words] == ["far", "greater", "than", "any", "similar",
                                                "object", "ever", "discovered"]


def test_figure6_three_phrases_with_their_registers(
        figure6: tuple[Schedule, TimedUtterance]) -> None:
    schedule, _ = figure6
    assert [(p.first_word, p.last_word, p.register) for p in schedule.phrases] \
        == [(FAR, GREATER, "HL"), (THAN, OBJECT, "HL-H"), (EVER, DISCOVERED, "L")]


def test_figure6_brow_underliner_from_similar_to_object(
        figure6: tuple[Schedule, TimedUtterance]) -> None:
    schedule, _ = figure6
    brow = one(schedule, "brow", "underliner", "1+2")
    assert (brow.first_word, brow.last_word) == (THAN, OBJECT)
    # "than" and "any" are unaccented: the peak waits for "similar".
    assert brow.peak_start == accented(schedule, SIMILAR).start
    assert brow.peak_end == accented(schedule, OBJECT).end
    assert brow.start < schedule.words[SIMILAR].start
    assert brow.start <= schedule.phrases[1].start
    assert brow.end >= schedule.phrases[1].end
    assert len(actions(schedule, "brow", "underliner")) == 1


def test_figure6_tr_jog_from_far_to_greater(figure6: tuple[Schedule, TimedUtterance]) -> None:
    schedule, _ = figure6
    jog = one(schedule, "jog", "underliner", "TR")
    assert (jog.first_word, jog.last_word) == (FAR, GREATER)
    assert jog.peak_start == accented(schedule, FAR).start
    assert jog.peak_end == accented(schedule, GREATER).end
    assert accented(schedule, GREATER) == syllables_of(schedule, GREATER)[0]  # GREAT-er
    assert jog.end >= schedule.phrases[0].end


@pytest.mark.parametrize("word,label", [(SIMILAR, "D*"), (EVER, "U*")])
def test_figure6_batons_peak_in_the_stressed_vowel(
        figure6: tuple[Schedule, TimedUtterance], word: int, label: str) -> None:
    schedule, utt = figure6
    baton = one(schedule, "jog", "baton", label)
    assert (baton.first_word, baton.last_word) == (word, word)
    syllable = accented(schedule, word)
    assert syllable == syllables_of(schedule, word)[0]  # SIM-i-lar, EV-er
    assert syllable.stress == 1 and syllable.accent == "L+H*"
    vowel = vowel_of(schedule, syllable)
    assert vowel.start <= baton.peak_start <= baton.peak_end <= vowel.end
    timed = timed_accented(utt, word)
    assert (vowel.start, vowel.end) == pytest.approx((timed.vowel_start, timed.vowel_end))
    if default_rules().batons["jog"].peak == "vowel_mid":
        assert baton.peak_start == pytest.approx(syllable.vowel_mid)


def test_figure6_discovered_accented_on_its_second_syllable(
        figure6: tuple[Schedule, TimedUtterance]) -> None:
    schedule, _ = figure6
    syls = syllables_of(schedule, DISCOVERED)
    assert len(syls) == 3
    assert [s.stress for s in syls] == [0, 1, 0]  # dis-COV-ered
    assert [s.accent for s in syls] == [None, "L+!H*", None]


def test_figure6_tones_on_their_words(figure6: tuple[Schedule, TimedUtterance]) -> None:
    schedule, _ = figure6
    by_word: dict[int, set[str]] = {}
    for t in schedule.tones:
        by_word.setdefault(t.word, set()).add(t.label)
    assert {"L+H*"} <= by_word[FAR]
    assert {"!H*", "H-"} <= by_word[GREATER]
    assert {"!H*", "L-"} <= by_word[OBJECT]
    assert {"L+!H*"} <= by_word[DISCOVERED]
    assert by_word.get(THAN, set()) == set() and by_word.get(ANY, set()) == set()


def test_figure6_accents_where_the_markup_put_them(
        figure6: tuple[Schedule, TimedUtterance]) -> None:
    schedule, _ = figure6
    marked = {w: word.attr("accent") for w, word in enumerate(schedule.words)}
    for w, accent in marked.items():
        found = [s.accent for s in syllables_of(schedule, w) if s.accent is not None]
        assert found == ([accent] if accent else []), schedule.words[w].text


# -- other markups (kal) --------------------------------------------------------------


def test_smile_underliner_over_a_phrase_and_a_smile_baton() -> None:
    schedule, utt = speak(SMILES, "kal")
    assert_sound(schedule)
    assert [(p.first_word, p.last_word) for p in schedule.phrases] == [(0, 3), (4, 6)]
    smile = one(schedule, "smile", "underliner", "S")
    assert (smile.first_word, smile.last_word) == (0, 3)
    assert smile.peak_start == accented(schedule, 2).start  # VER-y
    assert smile.peak_end == accented(schedule, 3).end  # HAP-py
    assert smile.start <= schedule.phrases[0].start and smile.end >= schedule.phrases[0].end
    baton = one(schedule, "smile", "baton", "S*")
    assert (baton.first_word, baton.last_word) == (5, 5)
    vowel = vowel_of(schedule, accented(schedule, 5))
    assert vowel.phone == "ow"
    assert vowel.start <= baton.peak_start <= baton.peak_end <= vowel.end
    if default_rules().batons["smile"].peak == "vowel":
        timed = timed_accented(utt, 5)
        assert (baton.peak_start, baton.peak_end) == (timed.vowel_start, timed.vowel_end)


@pytest.mark.parametrize("markup,word,stressed", [
    (FROWN, 2, 1),  # a-NOTH-er
    (STRESS_LATE, 2, 1),  # a-BOUT
])
def test_frown_baton_on_a_word_stressed_after_its_first_syllable(
        markup: str, word: int, stressed: int) -> None:
    schedule, utt = speak(markup, "kal")
    assert_sound(schedule)
    syls = syllables_of(schedule, word)
    assert syls[stressed].stress == 1 and syls[0].stress == 0
    assert accented(schedule, word) == syls[stressed]
    baton = one(schedule, "brow", "baton", "4*")
    assert baton.first_word == word
    vowel = vowel_of(schedule, syls[stressed])
    assert vowel.start <= baton.peak_start <= baton.peak_end <= vowel.end
    assert baton.peak_start > schedule.words[word].start  # not at the word's first syllable
    timed = timed_accented(utt, word)
    if default_rules().batons["brow"].peak == "vowel":
        assert (baton.peak_start, baton.peak_end) == (timed.vowel_start, timed.vowel_end)


def test_jog_baton_on_tomorrow_peaks_on_its_second_syllable() -> None:
    schedule, _ = speak(STRESS_LATE, "kal")
    syls = syllables_of(schedule, 4)
    # to-MOR-row (the CMU lexicon marks "row" stressed too; the accent is on "mor")
    assert len(syls) == 3 and [s.stress for s in syls][:2] == [0, 1]
    assert [s.accent for s in syls] == [None, "L+H*", None]
    baton = one(schedule, "jog", "baton", "D*")
    vowel = vowel_of(schedule, syls[1])
    assert vowel.start <= baton.peak_start <= baton.peak_end <= vowel.end


def test_blink_closes_at_the_accented_vowels_end() -> None:
    schedule, utt = speak(BLINK, "kal")
    assert_sound(schedule)
    blink = one(schedule, "blink", "blink", "blink")
    assert blink.first_word == 1
    syllable = accented(schedule, 1)  # YEL-low
    assert syllable == syllables_of(schedule, 1)[0]
    vowel = vowel_of(schedule, syllable)
    assert blink.peak_start == pytest.approx(vowel.end)
    assert blink.peak_start == timed_accented(utt, 1).vowel_end
    assert blink.start < blink.peak_start < blink.end


def test_brow_raise_baton_on_banana() -> None:
    schedule, utt = speak(BLINK, "kal")
    baton = one(schedule, "brow", "baton", "1+2*")
    syls = syllables_of(schedule, 2)
    assert len(syls) == 3 and accented(schedule, 2) == syls[1]  # ba-NAN-a
    vowel = vowel_of(schedule, syls[1])
    assert vowel.start <= baton.peak_start <= baton.peak_end <= vowel.end
    assert baton.peak_start > schedule.words[2].start
