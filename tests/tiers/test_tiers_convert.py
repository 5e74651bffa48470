"""Schedules and markup <-> tiers (docs/tiers.md): the conventions on Figure 6's golden
schedule, and schedule -> tiers -> markup -> tiers as a property over built schedules."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ruth_engine.markup.model import Attribute, Markup, Word
from ruth_engine.schedule.io import load_schedule
from ruth_engine.schedule.model import Phone, Schedule, Syllable, Tone
from ruth_engine.schedule.model import Word as SWord
from ruth_engine.tiers.convert import (label_note, markup_of, read_coding, schedule_to_tiers, tier_names,
                                     tiers_to_markup, words_tier)
from ruth_engine.tiers.eaf import eaf_text, parse_eaf
from ruth_engine.tiers.errors import TierError
from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier, TierSet
from ruth_engine.tiers.textgrid import parse_textgrid, textgrid_text
from ruth_engine.vocab import (ACCENTS, ACTION_CODES, BOUNDARY_TONES, PHRASE_ACCENTS,
                               REGISTERS, Channel)

GOLDEN = Path(__file__).resolve().parents[1] / "golden" / "schedule" / "figure6.kal.schedule.json"


@pytest.fixture(scope="module")
def figure6() -> Schedule:
    return load_schedule(GOLDEN)


def test_figure6_tiers_follow_the_conventions(figure6: Schedule) -> None:
    tiers = schedule_to_tiers(figure6)
    assert tiers.names == tier_names()
    assert (tiers.xmin, tiers.xmax) == (0.0, figure6.duration)
    words = tiers.interval_tier("words")
    assert words is not None and [i.label for i in words.items] == [w.text for w in figure6.words]
    breaks = tiers.point_tier("breaks")
    assert breaks is not None and [p.label for p in breaks.items] == list("13111314")
    assert breaks.items[1].time == figure6.words[1].end
    assert tiers.get("register") == IntervalTier("register", (
        Interval(0.22, 1.003216, "HL"), Interval(1.223216, 2.649226, "HL-H"),
        Interval(2.869226, 3.786365, "L")))
    # underliners span their words (first start to last end), not the derived action
    assert tiers.get("jog") == IntervalTier("jog", (Interval(0.22, 1.003216, "TR"),))
    assert tiers.get("brow") == IntervalTier("brow", (Interval(1.223216, 2.649226, "1+2"),))
    similar = [s for s in figure6.syllables if s.word == 4 and s.accent][0]
    jog_batons = tiers.point_tier("jog_batons")
    assert jog_batons is not None and jog_batons.items[0] == Point(similar.vowel_mid, "D*")
    tones = tiers.point_tier("tones")
    assert tones is not None and [(p.time, p.label) for p in tones.items] == \
        [(t.time, t.label) for t in figure6.tones]
    phones = tiers.interval_tier("phones")
    assert phones is not None and "pau" not in {i.label for i in phones.items}


def test_figure6_markup_comes_back_without_what_tiers_do_not_hold(figure6: Schedule) -> None:
    tiers = schedule_to_tiers(figure6)
    markup = tiers_to_markup(tiers)
    original = markup_of(figure6)
    drop = {"pos"}  # attributes the paper does not define are not tiers
    for ours, theirs in zip(markup.words, original.words):
        assert {(a.name, a.value) for a in ours.attributes} == \
            {(a.name, a.value) for a in theirs.attributes if a.name not in drop}
    assert schedule_to_tiers(figure6, markup) == tiers
    for text in (textgrid_text(tiers),):
        assert tiers_to_markup(parse_textgrid(text)) == markup
    assert tiers_to_markup(parse_eaf(eaf_text(tiers).encode())) == markup


# -- built schedules --------------------------------------------------------------------

@st.composite
def schedules(draw: st.DrawFn) -> Schedule:
    """Schedules of valid-shaped markup: phrases with accents and final tones, registers on
    phrase starts, non-nested underliners of two or more words, batons on accented words,
    blinks, and timing laid out word by word (syllables, phones, tones, pauses)."""
    n = draw(st.integers(1, 9))
    attrs: list[dict[str, str | None]] = [{} for _ in range(n)]
    ends = sorted(draw(st.sets(st.integers(0, n - 1), max_size=3)) | {n - 1})
    start = 0
    for end in ends:
        attrs[end]["tone"] = draw(st.sampled_from(PHRASE_ACCENTS + BOUNDARY_TONES))
        for i in range(start, end + 1):
            if draw(st.booleans()) or i == end:
                attrs[i]["accent"] = draw(st.sampled_from(ACCENTS))
        if draw(st.booleans()):
            attrs[start]["register"] = draw(st.sampled_from(tuple(REGISTERS)))
        if draw(st.booleans()) and "tone" not in attrs[start]:
            attrs[start]["tone"] = "%H"
        start = end + 1
    for channel in ACTION_CODES:
        name, i = channel.value, draw(st.integers(0, 2))
        while i + 1 < n:
            length = draw(st.integers(1, 3))
            last = min(i + length, n - 1)
            if draw(st.booleans()):
                attrs[i][name] = draw(st.sampled_from(ACTION_CODES[channel]))
                attrs[last][name] = None
            i = last + 1 + draw(st.integers(0, 2))
        for j in range(n):
            if name not in attrs[j] and "accent" in attrs[j] and draw(st.booleans()):
                attrs[j][name] = draw(st.sampled_from(ACTION_CODES[channel])) + "*"
    for j in range(n):
        if draw(st.booleans()):
            attrs[j]["blink"] = None
    return _laid_out(attrs, draw)


def _laid_out(attrs: list[dict[str, str | None]], draw: st.DrawFn) -> Schedule:
    t = draw(st.integers(0, 300)) / 1000
    words, syllables, phones, tones = [], [], [], []
    for i, a in enumerate(attrs):
        start = t
        count = draw(st.integers(1, 3))
        accented = draw(st.integers(0, count - 1))
        for k in range(count):
            s0, s1 = t, t + draw(st.integers(80, 300)) / 1000
            mid = round((s0 + s1) / 2, 6)
            accent = a.get("accent") if k == accented else None
            syllables.append(Syllable(i, s0, s1, int(k == accented), accent, mid))
            phones.append(Phone("ah", s0, s1, i))
            if accent:
                tones.append(Tone(accent, mid, i))
            t = s1
        words.append(SWord(f"w{i}", start, t, tuple(a.items())))
        tone = a.get("tone")
        if tone:
            tones.append(Tone(tone, start if tone == "%H" else t, i))
        if draw(st.booleans()):
            phones.append(Phone("pau", t, t + 0.1, None))
            t += 0.1
    return Schedule("speech.wav", t + 0.2, tuple(words), tuple(syllables), tuple(phones),
                    tuple(sorted(tones, key=lambda x: x.time)), (), (), ())


@settings(max_examples=200, deadline=None)  # timing varies on a loaded machine
@given(schedules())
def test_schedule_tiers_markup_tiers_is_lossless(schedule: Schedule) -> None:
    tiers = schedule_to_tiers(schedule)
    markup = tiers_to_markup(tiers)
    assert schedule_to_tiers(schedule, markup) == tiers
    assert tiers_to_markup(parse_textgrid(textgrid_text(tiers))) == markup
    for ours, theirs in zip(markup.words, markup_of(schedule).words):
        explicit = {(a.name, a.value) for a in theirs.attributes}
        rebuilt = {(a.name, a.value) for a in ours.attributes}
        assert explicit <= rebuilt and rebuilt - explicit <= {("register", "H")}


# -- tiers a coder wrote ----------------------------------------------------------------

def _coded(*tiers: IntervalTier | PointTier) -> TierSet:
    words = IntervalTier("words", (Interval(0.0, 0.5, "a"), Interval(0.5, 1.0, "b"),
                                   Interval(1.2, 1.8, "c")))
    return TierSet(0.0, 2.0, (words,) + tiers)


def test_points_go_to_the_word_they_end_and_initial_tones_to_the_word_they_start() -> None:
    markup = tiers_to_markup(_coded(PointTier("tones", (
        Point(0.25, "H*"), Point(0.5, "L- %H"), Point(1.1, "L-L%")))))
    assert [w.attributes for w in markup.words] == [
        (Attribute("accent", "H*"), Attribute("tone", "L-")),
        (Attribute("tone", "%H"),),
        (Attribute("tone", "L-L%"),)]  # 1.1 lies in a pause: the nearest word


@pytest.mark.parametrize("tier, message, markup", [
    (PointTier("tones", (Point(0.2, "H*"), Point(0.3, "L*"))),
     "word 1 'a' has accent 'H*' already; markup holds one accent per word, so RUTH animates "
     "'H*' and not 'L*'", "a[accent=H*] b c"),
    (PointTier("tones", (Point(0.2, "X*"),)), "an accent of uncertain type: RUTH animates H*",
     "a[accent=H*] b c"),
    (PointTier("tones", (Point(0.2, "HiF0"),)), "'HiF0' marks the highest F0 of the "
     "intermediate phrase; RUTH does not animate it (kept on the tier)", "a b c"),
    (PointTier("tones", (Point(0.2, "Q*!"),)), "Festival's rules have no Q*!: RUTH animates H*",
     "a[accent=H*] b c"),
    (PointTier("tones", (Point(0.2, "zz"),)), "'zz' is not a ToBI label RUTH knows; it is not "
     "animated (kept on the tier)", "a b c"),
    (IntervalTier("jog", (Interval(0.1, 0.4, "D"),)), "covers one word only ('a'); a markup "
     "underliner spans two words or more, so RUTH animates it as a baton D* on that word",
     "a[jog=D*] b c"),
    (IntervalTier("brow", (Interval(0.1, 0.9, "9"),)), "'9' is not a brow code RUTH animates "
     "(1+2, 4); not animated", "a b c"),
    (IntervalTier("register", (Interval(1.85, 1.95, "H"),)), "covers no word; not animated",
     "a b c"),
    (PointTier("smile_batons", (Point(0.2, "D*"),)), "'D*' is not a smile baton RUTH animates "
     "(S*); not animated", "a b c"),
])
def test_labels_ruth_cannot_animate_are_kept_and_noted(tier: IntervalTier | PointTier,
                                                       message: str, markup: str) -> None:
    coding = read_coding(_coded(tier))
    assert [n.message for n in coding.notes] == [message]
    assert coding.notes[0].tier == tier.name and coding.notes[0].index == len(tier.items) - 1
    assert _shown(coding.markup) == markup
    assert coding.words_tier == "words"


@pytest.mark.parametrize("labels, markup", [
    (("H*?", "L-?"), 'a[accent=H*,tone=L-] b c'),
    (("X*?", "X%?"), 'a[accent=H*,tone=L-L%] b c'),
    (("*?", "%r"), 'a[accent=H*] b c'),
    (("L+!H*", "!H-"), 'a[accent=L+!H*,tone=!H-] b c'),
    (("H+L*", "!H-H%"), 'a[accent=L*,tone=H-H%] b c'),
])
def test_the_tobi_inventory_opens(labels: tuple[str, ...], markup: str) -> None:
    tones = PointTier("tones", (Point(0.2, labels[0]), Point(0.5, labels[1])))
    breaks = PointTier("breaks", (Point(0.5, "4p"), Point(1.0, "3-"), Point(1.8, "1p")))
    coding = read_coding(_coded(tones, breaks))
    assert _shown(coding.markup) == markup
    assert all(n.tier == "tones" for n in coding.notes)


def test_a_lone_boundary_tone_joins_its_phrase_accent() -> None:
    tones = PointTier("tones", (Point(0.45, "L-"), Point(0.5, "L%"), Point(1.8, "H%")))
    coding = read_coding(_coded(tones))
    assert _shown(coding.markup) == 'a[tone=L-L%] b c[tone=H-H%]'
    assert "joined with 'L-' on word 1 'a': RUTH animates L-L%" in [n.message for n in coding.notes]


def test_edges_a_hair_past_a_word_boundary_do_not_take_the_next_word() -> None:
    brow = IntervalTier("brow", (Interval(0.0, 1.2001, "1+2"),))
    tones = PointTier("tones", (Point(0.2, "H*"), Point(0.5001, "L-")))
    coding = read_coding(_coded(brow, tones))
    assert _shown(coding.markup) == \
        'a[accent=H*,tone=L-,brow=1+2] b[brow] c'
    assert [n.message for n in coding.notes] == [
        "0.1 ms past the end of word 1 'a': taken as on its boundary (tolerance 10 ms)",
        "ends 0.1 ms into word 3 'c': taken as ending with 'b' (tolerance 10 ms)"]
    wide = IntervalTier("brow", (Interval(0.0, 1.3, "1+2"),))  # 100 ms into 'c': counted
    assert _shown(read_coding(_coded(wide)).markup) == 'a[brow=1+2] b c[brow]'


def test_no_words_tier() -> None:
    with pytest.raises(TierError, match="the tiers have no 'words' interval tier with words in it "
                       "\\(tiers: tones; also accepted: word, orthography, ortho, transcription; or name one with --words-tier\\)"):
        tiers_to_markup(TierSet(0.0, 1.0, (PointTier("tones"),)))


def test_a_word_tier_by_another_name_is_found() -> None:
    tierset = TierSet(0.0, 1.0, (IntervalTier("Word", (Interval(0.1, 0.5, "far"),)),
                                 IntervalTier("phrase", (Interval(0.1, 0.5, "p1"),))))
    assert [w.text for w in tiers_to_markup(tierset).words] == ["far"]


def test_markup_must_match_the_schedule(figure6: Schedule) -> None:
    with pytest.raises(TierError, match="the markup's words are not the schedule's words"):
        schedule_to_tiers(figure6, Markup((Word("far"),)))


def test_a_phone_tier_is_never_taken_as_words() -> None:
    phonemes = IntervalTier("phonemes", tuple(Interval(k / 10, (k + 1) / 10, p) for k, p in
                                              enumerate("DH AH0 K AE1 T".split())))
    with pytest.raises(TierError, match="'phonemes' holds phones, not words"):
        words_tier(TierSet(0.0, 1.0, (phonemes,)))
    ipa = IntervalTier("tier1", tuple(Interval(k / 10, (k + 1) / 10, p) for k, p in
                                      enumerate(["ð", "ə", "k", "æ", "t"])))
    with pytest.raises(TierError, match="tier 'tier1' holds phones \\(ð ə k æ t ...\\), not "
                       "words; give the tier of words \\(--words-tier NAME\\)"):
        words_tier(TierSet(0.0, 1.0, (ipa,)))
    with pytest.raises(TierError, match="tier 'tier1' holds phones"):
        words_tier(TierSet(0.0, 1.0, (ipa,)), "tier1")


def test_the_words_tier_by_name() -> None:
    mine = IntervalTier("spoken", (Interval(0.1, 0.5, "far"), Interval(0.5, 0.9, "greater")))
    other = IntervalTier("notes", (Interval(0.1, 0.5, "x"),))
    tierset = TierSet(0.0, 1.0, (other, mine))
    assert words_tier(tierset, "spoken") == mine
    with pytest.raises(TierError, match="there is no interval tier 'nope' to take as words "
                       "\\(interval tiers: notes, spoken\\)"):
        words_tier(tierset, "nope")
    assert read_coding(tierset, "spoken").words_tier == "spoken"


def _shown(markup: Markup) -> str:
    """``a[accent=H*,brow] b``: each word with its attributes (a bare tag without '=')."""
    def attr(a: Attribute) -> str:
        return a.name if a.value is None else f"{a.name}={a.value}"
    return " ".join(w.text + (f"[{','.join(map(attr, w.attributes))}]" if w.attributes else "")
                    for w in markup.words)


def test_what_ruth_does_with_each_label_for_its_tier() -> None:
    assert label_note("tones", "L+H*") is None and label_note("tones", "L- %H") is None
    assert label_note("tones", "X*?") == "uncertain whether accented, and of what type: RUTH animates H*"
    assert label_note("tones", "%r") == "'%r' marks the start of a pitch-range reset; RUTH does not animate it (kept on the tier)"
    assert label_note("breaks", "4p") is None and label_note("breaks", "3-") is None
    assert label_note("breaks", "5") == "'5' is not a ToBI break index (0-4, with - or p); kept, not used"
    assert label_note("brow", "1+2") is None and label_note("jog_batons", "D") is None
    assert label_note("brow", "AU9") == "'AU9' is not a brow code RUTH animates (1+2, 4); not animated"
    assert label_note("register", "HL-H") is None and label_note("my notes", "anything") is None
