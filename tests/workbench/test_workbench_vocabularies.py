"""A document's own vocabularies over its template (Qt-free)."""

from __future__ import annotations

from ruth_engine.tiers.model import PointTier, TierSet
from workbench import vocabularies as v
from workbench.tiers import default_template


def test_settings_round_trip_and_lay_over_the_template() -> None:
    template = default_template()
    tones = template.vocabularies()["tones"]
    own = v.custom("brow", ["4", " 1+2? ", "4", "", "a|b"])
    assert own.values == ("4", "1+2?")  # blanks, repeats and separators dropped
    assert v.setting_of(None, template) == "none"
    assert v.setting_of(tones, template) == f"cv:{tones.id}"
    assert v.setting_of(own, template) == "values:4|1+2?"
    tiers = TierSet(0.0, 1.0, (PointTier("gesture"),))
    settings = {"vocabulary:brow": "values:4|1+2?", "vocabulary:tones": "none",
                f"vocabulary:gesture": f"cv:{tones.id}", "pitch_floor_hz": 60.0}
    laid = v.applied(template, tiers, settings)
    assert laid.vocabularies()["brow"].values == ("4", "1+2?")
    assert "tones" not in laid.vocabularies()
    assert laid.vocabularies()["gesture"] == tones  # a tier of the coder's own, its kind kept
    assert next(s for s in laid.tiers if s.name == "gesture").kind == "point"
    assert default_template() == template  # the template itself is not changed
    assert v.vocabulary_of("cv:no-such-cv", "brow", template) == template.vocabularies()["brow"]
