"""The coding tiers of the Figure 6 schedule (the engine's tier model, laid out by the
ruth-coding template), the markup made from them, and the editor's geometry."""

from __future__ import annotations

from ruth_engine.markup.model import Markup
from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier
from workbench.tiers import (coding_tiers, default_template, envelopes, gap_around,
                             markup_from_tiers, nearest_boundary, span_for_new_interval)
from workbench_fakes import figure6_markup, golden_schedule

CODING = ("words", "phones", "tones", "breaks", "register", "brow", "brow_batons", "smile",
          "smile_batons", "jog", "jog_batons", "blinks")


def figure6_tiers():  # type: ignore[no-untyped-def]
    return coding_tiers(golden_schedule(), figure6_markup(), default_template())


def test_the_template_decides_the_rows_and_figure6s_labels_are_on_them() -> None:
    tiers = figure6_tiers()
    assert tiers.names == CODING == tuple(t.name for t in default_template().tiers)
    words = tiers.interval_tier("words")
    assert words is not None and [i.label for i in words.items] == [
        "far", "greater", "than", "any", "similar", "object", "ever", "discovered"]
    assert [p.label for p in tiers.point_tier("breaks").items] == ["1", "3", "1", "1", "1", "3", "1", "4"]  # type: ignore[union-attr]
    assert [i.label for i in tiers.interval_tier("register").items] == ["HL", "HL-H", "L"]  # type: ignore[union-attr]
    brow = tiers.interval_tier("brow")
    assert brow is not None and [i.label for i in brow.items] == ["1+2"]
    assert brow.items[0].start == words.items[2].start and brow.items[0].end == words.items[5].end
    assert [i.label for i in tiers.interval_tier("jog").items] == ["TR"]  # type: ignore[union-attr]
    assert [p.label for p in tiers.point_tier("jog_batons").items] == ["D*", "U*"]  # type: ignore[union-attr]
    assert tiers.point_tier("blinks").items == ()  # type: ignore[union-attr]


def test_the_markup_of_the_tiers_is_figure6_with_its_pos_carried_over() -> None:
    markup = markup_from_tiers(figure6_tiers(), figure6_markup())
    assert markup == figure6_markup()
    assert markup.words[5].value("pos") == "nn"
    assert (markup.words[2].line, markup.words[2].attributes[1].column) == (3, 3)  # word 3, attribute 2


def test_a_renamed_word_keeps_its_carried_attributes() -> None:
    tiers = figure6_tiers()
    words = tiers.interval_tier("words")
    assert words is not None
    renamed = words.items[5]
    tiers = tiers.with_tier(IntervalTier("words", words.items[:5] + (
        Interval(renamed.start, renamed.end, "objects"),) + words.items[6:]))
    markup = markup_from_tiers(tiers, figure6_markup())
    assert markup.words[5].text == "objects" and markup.words[5].value("pos") == "nn"


def test_the_actions_behind_each_row() -> None:
    schedule = golden_schedule()
    assert [e.label for e in envelopes(schedule, "brow")] == ["1+2"]
    assert [e.label for e in envelopes(schedule, "jog_batons")] == ["D*", "U*"]
    assert [e.label for e in envelopes(schedule, "jog")] == ["TR"]
    assert envelopes(schedule, "words") == ()


def test_where_a_new_interval_goes() -> None:
    tiers = figure6_tiers()
    words = tiers.interval_tier("words")
    assert words is not None
    w = words.items
    # on the brow tier over "far" (no brow there): the word under the mouse
    assert span_for_new_interval(tiers, "brow", (w[0].start + w[0].end) / 2, None) == (w[0].start, w[0].end)
    # a selection over "far greater": both words, from the first start to the last end
    assert span_for_new_interval(tiers, "smile", 0.0, (w[0].start + 0.01, w[1].end - 0.01)) == (w[0].start, w[1].end)
    # inside the 1+2 underliner there is no room
    assert span_for_new_interval(tiers, "brow", (w[3].start + w[3].end) / 2, None) is None
    # on the words tier: the gap around the mouse (after the last word, if there is one)
    assert gap_around(words, w[0].start / 2, tiers.xmin, tiers.xmax) == (tiers.xmin, w[0].start)
    assert nearest_boundary(words, w[1].end + 0.004, 0.005) == w[1].end
    assert nearest_boundary(words, w[1].end + 0.02, 0.005) is None


def test_a_schedule_without_markup_gives_tiers_too() -> None:
    tiers = coding_tiers(golden_schedule(), None, default_template())
    assert isinstance(tiers.get("tones"), PointTier)
    markup = markup_from_tiers(tiers, None)
    assert isinstance(markup, Markup) and len(markup.words) == 8
    assert isinstance(tiers.point_tier("tones").items[0], Point)  # type: ignore[union-attr]
