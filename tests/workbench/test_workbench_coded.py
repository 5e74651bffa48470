"""The coder's times, Qt-free: the document file keeps any tier set exactly (a property
test), a recording timed by its coded words and phones, a word boundary moving
its phones proportionally, the coded tiers coming back after Festival mode, and the tier
management edits."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier, TierSet
from workbench.docfile import WorkbenchFile, document_text, parse_document
from workbench.edits import (AddTier, DeleteTier, EditError, MoveBoundary, MoveTier,
                             RenameTier, UndoStack)
from workbench.recording import RecordingSource
from workbench.tiers import restore_coded
from workbench_fakes import figure6_markup, golden_schedule, utterance_of

LABELS = st.text(st.characters(blacklist_categories=("Cs", "Cc")), min_size=1,
                 max_size=12).filter(lambda s: s.strip() != "")


@st.composite
def tier_sets(draw: st.DrawFn) -> TierSet:
    tiers = []
    names = draw(st.lists(st.text("abcdefghij_", min_size=1, max_size=8), min_size=1,
                          max_size=5, unique=True))
    for name in names:
        times = sorted(set(draw(st.lists(st.floats(0.0, 10.0, allow_nan=False), max_size=12))))
        if draw(st.booleans()):
            pairs = list(zip(times[::2], times[1::2]))
            items = tuple(Interval(a, b, draw(LABELS)) for a, b in pairs if b > a)
            tiers.append(IntervalTier(name, items))
        else:
            tiers.append(PointTier(name, tuple(Point(t, draw(LABELS)) for t in times)))
    return TierSet(0.0, 10.0, tuple(tiers))


@settings(max_examples=60, deadline=None)
@given(tier_sets(), st.booleans())
def test_any_coded_tier_set_survives_the_document_file(tiers: TierSet, coded: bool) -> None:
    doc = WorkbenchFile(figure6_markup(), tiers=tiers, coded=coded)
    text = document_text(doc, Path("/tmp/x.ruthwb"))
    back = parse_document(text, "x.ruthwb", Path("/tmp"))
    assert back.tiers == tiers and back.coded == coded  # every time to the digit


def coded_figure6() -> TierSet:
    from workbench.tiers import coding_tiers, default_template

    return coding_tiers(golden_schedule(), figure6_markup(), default_template())


@pytest.mark.festival  # the coded phones' syllables and stress: Festival's lexicon
def test_a_coding_with_timed_words_and_phones_is_timed_by_it_without_the_aligner(tmp_path: Path) -> None:
    from recording_fakes import FakeAligner, recording_wav

    tiers = coded_figure6()
    words = list(tiers.interval_tier("words").items)
    k = next(k for k in range(len(words) - 1) if words[k].end == words[k + 1].start)
    moved = MoveBoundary(("words",), words[k].end, words[k].end - 0.031, ("phones",)).apply(tiers)
    aligner = FakeAligner()
    source = RecordingSource(recording_wav(tmp_path), aligner)
    loaded = source.load(figure6_markup(), coded=moved)
    assert aligner.calls == 0 and source.how == "coded"  # the engine's coded alignment
    timed = loaded.schedule
    coded_words = moved.interval_tier("words").items
    assert [(w.start, w.end) for w in timed.words] == [(w.start, w.end) for w in coded_words]
    phones = [p for p in timed.phones if p.phone != "pau"]
    coded_phones = [p for p in moved.interval_tier("phones").items]
    assert [(p.start, p.end) for p in phones] == [(p.start, p.end) for p in coded_phones]
    for s in timed.syllables:  # every syllable inside its coded word
        w = coded_words[s.word]
        assert w.start - 1e-9 <= s.start <= s.vowel_mid <= s.end <= w.end + 1e-9
    # without phones, the aligner places them inside the coded words, with no fit check
    bare = replace(moved, tiers=tuple(t for t in moved.tiers if t.name != "phones"))
    again = RecordingSource(source.path, aligner).load(figure6_markup(), coded=bare).schedule
    assert aligner.calls == 1 and [(w.start, w.end) for w in again.words] == \
        [(w.start, w.end) for w in coded_words]
    for k, word in enumerate(again.words):
        inside = [p for p in again.phones if p.word == k]
        assert inside and inside[0].start == word.start and inside[-1].end == word.end


def test_a_word_boundary_moves_the_phones_inside_proportionally() -> None:
    tiers = coded_figure6()
    words = tiers.interval_tier("words").items
    k = next(k for k in range(len(words) - 1) if words[k].end == words[k + 1].start)
    a, t, b = words[k].start, words[k].end, words[k + 1].end
    new = a + 0.5 * (t - a)
    moved = MoveBoundary(("words",), t, new, ("phones",)).apply(tiers)
    before = [p for p in tiers.interval_tier("phones").items if a <= p.start and p.end <= b]
    after = [p for p in moved.interval_tier("phones").items if a <= p.start and p.end <= b]
    for p, q in zip(before, after):
        if p.end <= t:
            assert q.end == pytest.approx(a + (p.end - a) * (new - a) / (t - a), abs=1e-12)
        else:
            assert q.start == pytest.approx(new + (p.start - t) * (b - new) / (b - t), abs=1e-12)
    # the phones elsewhere, and every other tier, untouched
    untouched = [p for p in tiers.interval_tier("phones").items if p.end <= a or p.start >= b]
    assert all(p in moved.interval_tier("phones").items for p in untouched)
    assert moved.get("tones") == tiers.get("tones")


def test_back_from_festival_the_coded_times_return_with_the_labels_edited() -> None:
    coded = coded_figure6()
    # Festival's times: every word 10 % longer, shifted 0.2 s
    def warp(t: float) -> float:
        return 0.2 + 1.1 * t
    shown = TierSet(0.0, warp(coded.xmax), tuple(
        IntervalTier(t.name, tuple(Interval(warp(i.start), warp(i.end), i.label)
                                   for i in t.items)) if isinstance(t, IntervalTier)
        else PointTier(t.name, tuple(Point(warp(p.time), p.label) for p in t.items))
        for t in coded.tiers))
    brow = shown.interval_tier("brow")
    shown = shown.with_tier(IntervalTier("brow", (Interval(brow.items[0].start, brow.items[0].end,
                                                           "4"),)))
    back = restore_coded(shown, coded)
    assert back is not None
    for name in ("words", "phones", "tones", "jog", "jog_batons"):
        assert back.get(name) == coded.get(name), name
    old = coded.interval_tier("brow").items[0]
    new = back.interval_tier("brow").items[0]
    assert new.label == "4" and new.start == pytest.approx(old.start) and \
        new.end == pytest.approx(old.end)


def test_tier_edits_and_their_refusals() -> None:
    tiers = coded_figure6()
    stack = UndoStack()
    t1 = stack.push(AddTier("gaze", "point", 2), tiers)
    assert t1.names[2] == "gaze" and isinstance(t1.get("gaze"), PointTier)
    t2 = stack.push(RenameTier("brow", "brow_coderB"), t1)
    assert "brow_coderB" in t2.names and t2.get("brow_coderB").items == tiers.get("brow").items
    t3 = stack.push(MoveTier("gaze", 0), t2)
    assert t3.names[0] == "gaze"
    t4 = stack.push(DeleteTier("blinks"), t3)
    assert "blinks" not in t4.names
    assert stack.undo() == t3 and stack.undo() == t2 and stack.undo() == t1
    with pytest.raises(EditError, match="cannot be deleted"):
        DeleteTier("words").apply(tiers)
    with pytest.raises(EditError, match="keeps its name"):
        RenameTier("words", "w").apply(tiers)
    with pytest.raises(EditError, match="already"):
        AddTier("tones", "interval").apply(tiers)
    with pytest.raises(EditError, match="needs a name"):
        AddTier("  ", "point").apply(tiers)
