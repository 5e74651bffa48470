"""derive_schedule on hand-built timed utterances (no Festival), and the viseme table.

The utterances are built phone by phone so every expected time can be worked out from
the construction; expected action times are computed from the rules object, never
copied from rules.toml, so the tests follow a change of defaults.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ruth_engine.errors import ScheduleError
from ruth_engine.markup.reader import parse_markup
from ruth_engine.schedule.derive import derive_schedule
from ruth_engine.schedule.model import Action, Phone, Schedule
from ruth_engine.schedule.rules import BatonRule, Rules, UnderlinerRule, default_rules
from ruth_engine.schedule.visemes import viseme_classes, visemes_for
from ruth_engine.timed import TimedPhone, TimedSyllable, TimedUtterance, TimedWord

VOWELS = frozenset("aa ae ah ao aw ax axr ay eh el em en er ey ih iy ow oy uh uw".split())
CONSONANT_S, VOWEL_S, PAUSE_S = 0.06, 0.11, 0.2  # phone durations of the built utterances


@dataclass(frozen=True)
class Syl:
    phones: str  # space-separated radio phones
    stress: int = 0
    accent: str | None = None


def utterance(words: Sequence[tuple[str, Sequence[Syl]]], *, lead: float = PAUSE_S,
              pause_after: Sequence[int] = (), tail: float = PAUSE_S) -> TimedUtterance:
    """Words spoken back to back, a pause before the first, after the words whose indices
    are in ``pause_after``, and ``tail`` seconds of audio after the last phone."""
    t = 0.0
    out_words: list[TimedWord] = []
    syllables: list[TimedSyllable] = []
    phones: list[TimedPhone] = []
    if lead:
        phones.append(TimedPhone("pau", 0.0, lead, None, None))
        t = lead
    for w, (text, syls) in enumerate(words):
        word_start = t
        for syl in syls:
            syl_start, vowel = t, None
            for name in syl.phones.split():
                length = VOWEL_S if name in VOWELS else CONSONANT_S
                phones.append(TimedPhone(name, t, t + length, len(syllables), w))
                if vowel is None and name in VOWELS:
                    vowel = (t, t + length)
                t += length
            vs, ve = vowel or (syl_start, t)
            syllables.append(TimedSyllable(w, syl_start, t, syl.stress, syl.accent, vs, ve))
        out_words.append(TimedWord(text, word_start, t, 4 if w in pause_after else 1))
        if w in pause_after:
            phones.append(TimedPhone("pau", t, t + PAUSE_S, None, None))
            t += PAUSE_S
    return TimedUtterance(tuple(out_words), tuple(syllables), tuple(phones), (), (), t + tail)


# "the big tomato is green / another one arrived": two phrases; "tomato" and "another"
# and "arrived" carry their accent on the second syllable.
WORDS: list[tuple[str, list[Syl]]] = [
    ("the", [Syl("dh ax")]),
    ("big", [Syl("b ih g", 1, "H*")]),
    ("tomato", [Syl("t ax"), Syl("m ey", 1, "L+H*"), Syl("t ow")]),
    ("is", [Syl("ih z", 1)]),
    ("green", [Syl("g r iy n", 1, "H*")]),
    ("another", [Syl("ax"), Syl("n ah dh", 1, "H*"), Syl("er")]),
    ("one", [Syl("w ah n", 1)]),
    ("arrived", [Syl("er"), Syl("r ay v d", 1, "L+!H*")]),
]
ATTRS = [
    '(register "L")',
    '(accent "H*")',
    '(accent "L+H*")',
    '',
    '(accent "H*") (tone "L-")',
    '(accent "H*")',
    '',
    '(accent "L+!H*") (tone "L-L%")',
]


def markup_with(extra: dict[int, str]) -> str:
    entries = [f'({text} ({ATTRS[i]} {extra.get(i, "")}))' for i, (text, _) in enumerate(WORDS)]
    return "(" + "\n ".join(entries) + ")"


def derive(extra: dict[int, str], rules: Rules | None = None,
           utt: TimedUtterance | None = None) -> tuple[Schedule, TimedUtterance]:
    utt = utt or utterance(WORDS, pause_after=(4,))
    return derive_schedule(parse_markup(markup_with(extra)), utt, "a.wav", rules), utt


def only(schedule: Schedule, channel: str, kind: str) -> Action:
    found = [a for a in schedule.actions if a.channel == channel and a.kind == kind]
    assert len(found) == 1, schedule.actions
    return found[0]


def syllable(utt: TimedUtterance, word: int, k: int) -> TimedSyllable:
    return utt.syllables[utt.syllables_of(word)[k]]


def assert_well_formed(schedule: Schedule) -> None:
    for a in schedule.actions:
        assert 0.0 <= a.start <= a.peak_start <= a.peak_end <= a.end <= schedule.duration, a


# -- the schedule's plain data --------------------------------------------------------


def test_words_syllables_phones_carried_over() -> None:
    schedule, utt = derive({})
    assert [w.text for w in schedule.words] == [t for t, _ in WORDS]
    assert [(w.start, w.end) for w in schedule.words] == [(w.start, w.end) for w in utt.words]
    assert schedule.words[4].attrs == (("accent", "H*"), ("tone", "L-"))
    assert [(s.word, s.start, s.end, s.stress, s.accent, s.vowel_mid) for s in schedule.syllables] \
        == [(s.word, s.start, s.end, s.stress, s.accent, s.vowel_mid) for s in utt.syllables]
    assert [(p.phone, p.start, p.end, p.word) for p in schedule.phones] \
        == [(p.phone, p.start, p.end, p.word) for p in utt.phones]
    assert schedule.audio == "a.wav" and schedule.duration == utt.duration


def test_phrases_and_registers() -> None:
    schedule, utt = derive({5: '(register "HL-H")'})
    assert [(p.first_word, p.last_word, p.register) for p in schedule.phrases] \
        == [(0, 4, "L"), (5, 7, "HL-H")]
    assert schedule.phrases[0].start == utt.words[0].start
    assert schedule.phrases[1].end == utt.words[7].end


def test_phrase_without_register_gets_the_default_h() -> None:
    schedule, _ = derive({})
    assert schedule.phrases[1].register == "H"


def test_bare_attribute_is_kept_as_none() -> None:
    schedule, _ = derive({2: '(brow "1+2")', 4: "(brow)"})
    assert ("brow", None) in schedule.words[4].attrs
    assert schedule.words[4].attr("brow") is None


# -- underliners ----------------------------------------------------------------------


def test_underliner_opened_mid_phrase_covers_whole_phrases() -> None:
    # Opened on "tomato" (third word of phrase 1), closed on "another" (first of phrase 2).
    schedule, utt = derive({2: '(brow "1+2")', 5: "(brow)"})
    brow = only(schedule, "brow", "underliner")
    assert (brow.first_word, brow.last_word) == (0, 7)
    assert brow.label == "1+2"


def test_underliner_within_one_phrase_still_covers_that_phrase() -> None:
    schedule, utt = derive({6: '(jog "TR")', 7: "(jog)"})
    jog = only(schedule, "jog", "underliner")
    assert (jog.first_word, jog.last_word) == (5, 7)
    # Peak from "another"'s accented (2nd) syllable to "arrived"'s accented (2nd) one,
    # though the tag sat on the unaccented "one".
    assert jog.peak_start == syllable(utt, 5, 1).start
    assert jog.peak_end == syllable(utt, 7, 1).end


def test_underliner_peak_runs_from_first_to_last_accented_syllable() -> None:
    schedule, utt = derive({3: '(smile "S")', 4: "(smile)"})
    smile = only(schedule, "smile", "underliner")
    assert (smile.first_word, smile.last_word) == (0, 4)
    # "the" is unaccented: the peak starts on "big", not at the phrase start.
    assert smile.peak_start == syllable(utt, 1, 0).start
    assert smile.peak_start > utt.words[0].start
    assert smile.peak_end == syllable(utt, 4, 0).end


def test_underliner_peak_starts_on_a_second_syllable_accent() -> None:
    # Phrase 2 starts with "another", accented on its 2nd syllable.
    schedule, utt = derive({5: '(brow "4")', 7: "(brow)"})
    brow = only(schedule, "brow", "underliner")
    assert brow.peak_start == syllable(utt, 5, 1).start
    assert brow.peak_start > utt.words[5].start
    assert brow.peak_end == syllable(utt, 7, 1).end
    assert brow.peak_end == utt.words[7].end  # "arrived": last syllable accented


def test_underliner_ramps_follow_lead_and_lag() -> None:
    rules = default_rules()
    rule = replace(rules.underliners["brow"], lead=0.3, lag=0.4, min_attack=0.0, min_decay=0.0)
    rules = replace(rules, underliners={**rules.underliners, "brow": rule})
    # A long pause before the first word, so the lead ramp is not clamped at 0.
    utt = utterance(WORDS, lead=0.5, pause_after=(4,), tail=1.0)
    schedule, _ = derive({0: '(brow "1+2")', 4: "(brow)"}, rules, utt)
    brow = only(schedule, "brow", "underliner")
    assert brow.start == pytest.approx(utt.words[0].start - 0.3)
    assert brow.end == pytest.approx(utt.words[4].end + 0.4)
    assert brow.intensity == rule.intensity and brow.shape == rule.shape


def test_underliner_min_attack_and_decay_keep_ramps_open() -> None:
    # Phrase 2's first and last syllables are accented: with lead = lag = 0 the ramps
    # would collapse; min_attack/min_decay keep them.
    rules = default_rules()
    rule = replace(rules.underliners["jog"], lead=0.0, lag=0.0, min_attack=0.25, min_decay=0.35)
    rules = replace(rules, underliners={**rules.underliners, "jog": rule})
    words = WORDS[:5] + [("another", [Syl("n ah", 1, "H*")]), WORDS[6], WORDS[7]]
    utt = utterance(words, pause_after=(4,), tail=1.0)
    schedule, _ = derive({5: '(jog "D")', 7: "(jog)"}, rules, utt)
    jog = only(schedule, "jog", "underliner")
    assert jog.peak_start == utt.words[5].start
    assert jog.start == pytest.approx(jog.peak_start - 0.25)
    assert jog.peak_end == utt.words[7].end
    assert jog.end == pytest.approx(jog.peak_end + 0.35)


def test_underliner_uses_the_larger_of_lead_and_min_attack() -> None:
    schedule, utt = derive({5: '(brow "1+2")', 7: "(brow)"})
    rule = default_rules().underliners["brow"]
    brow = only(schedule, "brow", "underliner")
    expected_start = min(utt.words[5].start - rule.lead, brow.peak_start - rule.min_attack)
    expected_end = max(utt.words[7].end + rule.lag, brow.peak_end + rule.min_decay)
    assert brow.start == pytest.approx(max(expected_start, 0.0))
    assert brow.end == pytest.approx(min(expected_end, utt.duration))


def test_two_underliners_on_one_channel() -> None:
    schedule, _ = derive({0: '(jog "TR")', 1: "(jog)", 5: '(jog "U")', 7: "(jog)"})
    jogs = [a for a in schedule.actions if a.channel == "jog"]
    assert [(a.label, a.first_word, a.last_word) for a in jogs] == [("TR", 0, 4), ("U", 5, 7)]


def test_underliner_never_closed_gives_no_action() -> None:
    schedule, _ = derive({2: '(brow "1+2")'})
    assert schedule.actions == ()


def test_actions_sorted_by_start() -> None:
    schedule, _ = derive({0: '(jog "TR")', 4: "(jog)", 5: '(brow "4*") (blink)',
                          2: '(smile "S*")'})
    starts = [a.start for a in schedule.actions]
    assert starts == sorted(starts)


# -- batons ---------------------------------------------------------------------------


def test_brow_baton_holds_over_the_accented_vowel() -> None:
    schedule, utt = derive({5: '(brow "1+2*")'})
    rule = default_rules().batons["brow"]
    assert rule.peak == "vowel"
    baton = only(schedule, "brow", "baton")
    accented = syllable(utt, 5, 1)  # a-NOTH-er
    assert (baton.peak_start, baton.peak_end) == (accented.vowel_start, accented.vowel_end)
    assert baton.start == pytest.approx(accented.vowel_start - rule.attack)
    assert baton.end == pytest.approx(accented.vowel_end + rule.decay)
    assert (baton.label, baton.first_word, baton.last_word) == ("1+2*", 5, 5)


def test_jog_baton_peaks_at_the_vowel_mid() -> None:
    schedule, utt = derive({2: '(jog "D*")'})
    rule = default_rules().batons["jog"]
    assert rule.peak == "vowel_mid"
    baton = only(schedule, "jog", "baton")
    accented = syllable(utt, 2, 1)  # to-MA-to
    assert baton.peak_start == baton.peak_end == accented.vowel_mid
    assert accented.vowel_start < baton.peak_start < accented.vowel_end
    assert baton.start == pytest.approx(accented.vowel_mid - rule.attack)
    assert baton.end == pytest.approx(accented.vowel_mid + rule.decay)


@pytest.mark.parametrize("peak", ["vowel", "vowel_mid"])
def test_baton_peak_setting_is_obeyed(peak: str) -> None:
    rules = default_rules()
    rule: BatonRule = replace(rules.batons["smile"], peak=peak)
    rules = replace(rules, batons={**rules.batons, "smile": rule})
    schedule, utt = derive({7: '(smile "S*")'}, rules)
    baton = only(schedule, "smile", "baton")
    accented = syllable(utt, 7, 1)  # ar-RIVED
    if peak == "vowel":
        assert (baton.peak_start, baton.peak_end) == (accented.vowel_start, accented.vowel_end)
    else:
        assert baton.peak_start == baton.peak_end == accented.vowel_mid


def test_baton_uses_the_accented_syllable_not_the_first_stressed() -> None:
    # "tomato" given stress on its 1st syllable too: the accent decides.
    words = list(WORDS)
    words[2] = ("tomato", [Syl("t ax", 1), Syl("m ey", 1, "L+H*"), Syl("t ow")])
    utt = utterance(words, pause_after=(4,))
    schedule, _ = derive({2: '(brow "4*")'}, utt=utt)
    baton = only(schedule, "brow", "baton")
    assert baton.peak_start == syllable(utt, 2, 1).vowel_start


# -- blinks ---------------------------------------------------------------------------


def test_blink_closes_at_the_end_of_the_accented_vowel() -> None:
    schedule, utt = derive({5: "(blink)"})
    rule = default_rules().blink
    blink = only(schedule, "blink", "blink")
    vowel_end = syllable(utt, 5, 1).vowel_end  # a-NOTH-er: "ah" ends here
    assert vowel_end < syllable(utt, 5, 1).end  # the vowel, not the syllable
    assert blink.peak_start == vowel_end
    assert blink.start == pytest.approx(vowel_end - rule.close)
    assert blink.peak_end == pytest.approx(vowel_end + rule.closed)
    assert blink.end == pytest.approx(vowel_end + rule.closed + rule.open)
    assert (blink.label, blink.first_word, blink.intensity) == ("blink", 5, rule.intensity)


def test_blink_on_an_unaccented_word_uses_its_primary_stress() -> None:
    words = list(WORDS)
    words[3] = ("about", [Syl("ax"), Syl("b aw t", 1)])
    utt = utterance(words, pause_after=(4,))
    schedule, _ = derive({3: "(blink)"}, utt=utt)
    blink = only(schedule, "blink", "blink")
    assert blink.peak_start == syllable(utt, 3, 1).vowel_end


def test_blink_on_a_word_without_stress_uses_its_first_syllable() -> None:
    schedule, utt = derive({0: "(blink)"})
    assert only(schedule, "blink", "blink").peak_start == syllable(utt, 0, 0).vowel_end


def test_blink_on_a_word_without_syllables_is_an_error() -> None:
    utt = utterance(WORDS, pause_after=(4,))
    utt = replace(utt, syllables=tuple(s for s in utt.syllables if s.word != 3))
    with pytest.raises(ScheduleError, match=r"word 3 \('is'\) has no syllables"):
        derive({3: "(blink)"}, utt=utt)


# -- clamping, rules, errors ----------------------------------------------------------


def test_actions_are_clamped_inside_the_audio() -> None:
    # No pause before the first word and none after the last: every ramp runs off an edge.
    utt = utterance(WORDS, lead=0.0, pause_after=(4,), tail=0.0)
    schedule, _ = derive({0: '(brow "1+2") (blink) (smile "S*")', 1: "(brow)",
                          5: '(jog "U")', 7: '(jog) (brow "4*") (blink) (smile "S*")'},
                         utt=utt)
    assert len(schedule.actions) == 7
    assert_well_formed(schedule)
    assert min(a.start for a in schedule.actions) == 0.0
    assert max(a.end for a in schedule.actions) == schedule.duration


def test_custom_rules_change_the_times() -> None:
    extra = {0: '(jog "TR")', 4: "(jog)", 5: '(brow "1+2*") (blink)', 2: '(smile "S*")'}
    default, _ = derive(extra)
    rules = default_rules()
    rules = replace(
        rules,
        underliners={**rules.underliners,
                     "jog": UnderlinerRule(0.5, 0.0, 0.9, 0.0, 0.9, "linear")},
        batons={**rules.batons, "brow": BatonRule(0.3, "vowel_mid", 0.05, 0.05, "linear")},
        blink=replace(rules.blink, close=0.01, open=0.5),
    )
    custom, utt = derive(extra, rules)
    by = {(a.channel, a.kind): a for a in custom.actions}
    old = {(a.channel, a.kind): a for a in default.actions}
    jog = by[("jog", "underliner")]
    assert (jog.intensity, jog.shape) == (0.5, "linear")
    assert jog.end == pytest.approx(utt.words[4].end + 0.9)
    assert jog.end != old[("jog", "underliner")].end
    brow = by[("brow", "baton")]
    assert brow.peak_start == brow.peak_end == syllable(utt, 5, 1).vowel_mid
    assert brow.intensity == 0.3 and brow.end - brow.peak_end == pytest.approx(0.05)
    blink = by[("blink", "blink")]
    assert blink.peak_start - blink.start == pytest.approx(0.01)
    assert blink.end != old[("blink", "blink")].end
    assert by[("smile", "baton")] == old[("smile", "baton")]  # untouched rule, same action


def test_mismatched_word_counts_raise() -> None:
    utt = utterance(WORDS[:-1])
    with pytest.raises(ScheduleError, match="the markup has 8 words but the timed utterance 7"):
        derive_schedule(parse_markup(markup_with({})), utt, "a.wav")


_seconds = st.floats(0.0, 2.0, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(lead=_seconds, lag=_seconds, attack=_seconds, decay=_seconds,
       head=st.sampled_from([0.0, 0.05, 0.3]), tail=st.sampled_from([0.0, 0.05, 0.3]))
def test_any_rules_keep_actions_in_order_and_inside_the_audio(
        lead: float, lag: float, attack: float, decay: float, head: float, tail: float) -> None:
    rules = default_rules()
    under = {c: replace(r, lead=lead, lag=lag, min_attack=attack, min_decay=decay)
             for c, r in rules.underliners.items()}
    batons = {c: replace(r, attack=attack, decay=decay) for c, r in rules.batons.items()}
    rules = replace(rules, underliners=under, batons=batons,
                    blink=replace(rules.blink, close=attack, closed=lead, open=decay))
    utt = utterance(WORDS, lead=head, pause_after=(4,), tail=tail)
    schedule, _ = derive({0: '(brow "1+2") (blink)', 4: "(brow)", 2: '(jog "D*")',
                          5: '(smile "S")', 7: '(smile) (brow "4*") (blink)'}, rules, utt)
    assert len(schedule.actions) == 6
    assert_well_formed(schedule)


# -- visemes --------------------------------------------------------------------------

RADIO_PHONES = ("aa ae ah ao aw ax axr ay b ch d dh dx eh el em en er ey f g hh hv ih iy jh "
                "k l m n nx ng ow oy p r s sh t th uh uw v w y z zh pau h# brth").split()
DIPHTHONGS = {"ay": ("aa", "ih"), "aw": ("aa", "ou"), "ey": ("E", "ih"), "oy": ("oh", "ih"),
              "ow": ("oh", "ou")}


def phones(names: str, step: float = 0.1) -> list[Phone]:
    return [Phone(n, i * step, (i + 1) * step, None if n == "pau" else 0)
            for i, n in enumerate(names.split())]


@pytest.mark.parametrize("name", RADIO_PHONES)
def test_every_radio_phone_has_a_viseme(name: str) -> None:
    visemes = visemes_for(phones(f"{name} aa"))
    mine = [v for v in visemes if v.start < 0.1]
    assert mine and all(v.phone == name for v in mine)
    assert all(v.viseme in viseme_classes() for v in visemes)
    assert mine[0].start == 0.0 and mine[-1].end == pytest.approx(0.1)


@pytest.mark.parametrize("name", ["pau", "h#", "brth"])
def test_silences_are_sil(name: str) -> None:
    assert [v.viseme for v in visemes_for(phones(name))] == ["sil"]


@pytest.mark.parametrize("name,expected", sorted(DIPHTHONGS.items()))
def test_diphthongs_split_in_two_halves(name: str, expected: tuple[str, str]) -> None:
    first, second = visemes_for([Phone(name, 1.0, 1.3, 0)])
    assert (first.viseme, second.viseme) == expected
    assert (first.phone, second.phone) == (name, name)
    assert (first.start, first.end, second.start, second.end) \
        == pytest.approx((1.0, 1.15, 1.15, 1.3))


@pytest.mark.parametrize("h", ["hh", "hv"])
@pytest.mark.parametrize("following,expected", [
    ("aa", "aa"), ("iy", "ih"), ("uw", "ou"), ("ao", "oh"), ("eh", "E"), ("er", "RR"),
    ("ay", "aa"), ("ow", "oh"), ("ey", "E"),
])
def test_h_takes_the_next_vowels_class(h: str, following: str, expected: str) -> None:
    visemes = visemes_for(phones(f"pau {h} {following} t"))
    assert [v.viseme for v in visemes if v.phone == h] == [expected]


def test_h_before_silence_is_a_neutral_open_mouth() -> None:
    visemes = visemes_for(phones("aa hh pau iy"))
    assert [v.viseme for v in visemes if v.phone == "hh"] == ["ih"]


def test_h_at_the_end_is_a_neutral_open_mouth() -> None:
    assert visemes_for(phones("aa hh"))[-1].viseme == "ih"


def test_unknown_phone_is_an_error_naming_it() -> None:
    with pytest.raises(ScheduleError, match=r"phone 'qx' at 0\.100 s has no viseme; "
                                            r"expected one of .*\baa\b.*\bzh\b"):
        visemes_for(phones("pau qx aa"))


def test_visemes_cover_the_phones_exactly() -> None:
    seq = phones(" ".join(RADIO_PHONES))
    visemes = visemes_for(seq)
    assert visemes[0].start == seq[0].start and visemes[-1].end == seq[-1].end
    for a, b in zip(visemes, visemes[1:]):
        assert a.end == pytest.approx(b.start)
        assert a.start < a.end
    assert len(visemes) == len(seq) + len(DIPHTHONGS)


def test_schedule_has_visemes_of_its_phones() -> None:
    schedule, _ = derive({})
    expected = [p.phone for p in schedule.phones for _ in range(2 if p.phone in DIPHTHONGS else 1)]
    assert [v.phone for v in schedule.visemes] == expected
