"""The Qt-free document under edits: the markup follows the tiers, problems land on the tier
where they are, valid edits ask for speech, invalid ones keep the last good speech, and an
edit makes the request in flight stale."""

from __future__ import annotations

import pytest

from ruth_engine.markup.model import Markup
from ruth_engine.tiers.model import Interval, IntervalTier
from workbench.document import Document, Reply
from workbench.edits import AddInterval, AddPoint, Delete, Relabel
from workbench.sources import synthesis_job
from workbench.validation import check_tiers
from workbench_fakes import FakeSynthesiser, figure6_markup


@pytest.fixture
def doc() -> Document:
    d = Document()
    d.set_markup(figure6_markup())
    d.accept(Reply(d.new_request(), synthesis_job(figure6_markup(), FakeSynthesiser())()))
    assert d.tiers is not None and d.markup_valid
    return d


def edited(doc: Document) -> list[Markup]:
    seen: list[Markup] = []
    doc.markup_edited.connect(seen.append)
    return seen


def test_a_brow_relabel_changes_the_markup_and_asks_for_speech(doc: Document) -> None:
    asked = edited(doc)
    assert doc.edit(Relabel("brow", 0, "4"))
    assert doc.markup is not None and doc.markup.words[2].value("brow") == "4"
    assert doc.markup.words[5].value("pos") == "nn"  # carried: no tier shows it
    assert asked == [doc.markup] and doc.problems == ()
    assert doc.undo() and doc.markup.words[2].value("brow") == "1+2"
    assert len(asked) == 1  # back to what the speech on screen says: nothing to ask
    assert doc.redo() and doc.markup.words[2].value("brow") == "4"
    assert len(asked) == 2 and asked[-1] == doc.markup


def test_a_word_label_edit_changes_the_words(doc: Document) -> None:
    assert doc.edit(Relabel("words", 5, "objects"))
    assert doc.markup is not None and [w.text for w in doc.markup.words][5] == "objects"
    assert doc.markup.words[5].value("accent") == "!H*"  # the tones stay on their word


def test_a_label_outside_the_vocabulary_is_kept_but_flagged_on_its_tier(doc: Document) -> None:
    asked, shown = edited(doc), doc.loaded
    assert doc.edit(Relabel("brow", 0, "9"))
    brow = doc.tiers.interval_tier("brow")  # type: ignore[union-attr]
    assert brow is not None and brow.items[0].label == "9"
    [problem] = doc.problems
    assert problem.tier == "brow" and (problem.start, problem.end) == (brow.items[0].start, brow.items[0].end)
    assert "'9' is not in the brow vocabulary" in problem.message and "1+2, 4" in problem.message
    assert asked == [] and doc.loaded is shown  # the last good speech stays


def test_markup_problems_land_on_the_tier_of_their_attribute(doc: Document) -> None:
    tiers = doc.tiers
    assert tiers is not None
    words = tiers.interval_tier("words").items  # type: ignore[union-attr]
    # a brow baton on "any", which has no pitch accent
    t = (words[3].start + words[3].end) / 2
    doc.edit(AddPoint("brow_batons", t, "4*"))
    [problem] = doc.problems
    assert problem.tier == "brow_batons" and problem.start == t
    assert "needs a pitch accent" in problem.message
    doc.undo()
    assert doc.problems == ()
    # the accents of "far greater" deleted: that phrase has none, shown on the tones
    doc.edit(Delete("tones", 0))
    doc.edit(Delete("tones", 0))
    [problem] = doc.problems
    assert problem.tier == "tones" and "no pitch accent" in problem.message
    assert (problem.start, problem.end) == (words[0].start, words[1].end)


def test_an_underliner_over_one_word_is_flagged(doc: Document) -> None:
    words = doc.tiers.interval_tier("words").items  # type: ignore[union-attr]
    doc.edit(AddInterval("smile", words[0].start, words[0].end, "S"))
    [problem] = doc.problems
    assert problem.tier == "smile" and "covers one word only ('far')" in problem.message


def test_an_edit_makes_the_request_in_flight_stale(doc: Document) -> None:
    loaded = doc.loaded
    assert loaded is not None
    request = doc.new_request()
    doc.edit(Relabel("brow", 0, "4"))
    assert not doc.busy
    assert not doc.accept(Reply(request, loaded))  # said the markup before the edit: dropped
    newer = doc.new_request()
    assert doc.accept(Reply(newer, synthesis_job(doc.markup, FakeSynthesiser())()))  # type: ignore[arg-type]
    assert doc.tiers.interval_tier("brow").items[0].label == "4"  # type: ignore[union-attr]


def test_after_new_speech_the_tiers_take_its_times(doc: Document) -> None:
    words = doc.tiers.interval_tier("words")  # type: ignore[union-attr]
    assert words is not None
    shifted = IntervalTier("words", (Interval(words.items[0].start, words.items[0].end + 0.01,
                                              "far"),) + (Interval(words.items[1].start + 0.01,
                                                                  words.items[1].end, "greater"),)
                           + words.items[2:])
    assert doc.replace_tiers(doc.tiers.with_tier(shifted), "move")  # type: ignore[union-attr]
    assert doc.markup_valid
    doc.accept(Reply(doc.new_request(), synthesis_job(doc.markup, FakeSynthesiser())()))  # type: ignore[arg-type]
    assert doc.tiers.interval_tier("words") == words  # type: ignore[union-attr]
    assert doc.history.can_undo  # the new times are not an edit


def test_check_tiers_places_a_conflict_on_its_word() -> None:
    d = Document()
    d.set_markup(figure6_markup())
    d.accept(Reply(d.new_request(), synthesis_job(figure6_markup(), FakeSynthesiser())()))
    tiers = d.tiers
    assert tiers is not None
    words = tiers.interval_tier("words").items  # type: ignore[union-attr]
    # a second accent on "far"
    both = AddPoint("tones", words[0].start + 0.01, "H*").apply(tiers)
    checked = check_tiers(both, d.template, figure6_markup())
    assert not checked.valid  # RUTH would animate one of the two: a problem, on its point
    [problem] = [p for p in checked.problems if "has accent" in p.message]
    assert not problem.is_note and problem.tier == "tones"
    assert words[0].start <= problem.start == problem.end < words[0].end
