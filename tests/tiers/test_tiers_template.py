"""Corpus templates: the TOML files, their vocabularies (those of ruth_engine/vocab.py),
the generated ELAN templates, and new annotations of a recording."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ruth_engine.tiers.convert import tier_names
from ruth_engine.tiers.eaf import eaf_text
from ruth_engine.tiers.errors import TierFormatError
from ruth_engine.tiers.model import Interval, IntervalTier
from ruth_engine.tiers.template import (TEMPLATE_DATE, TEMPLATE_DIR, available_templates,
                                        load_template, new_annotation, speech_extent,
                                        transcript_words, words_tier)
from ruth_engine.tiers.tobi import BREAK_INDICES, TOBI_TONES, is_break_index
from ruth_engine.vocab import (ACCENTS, BROW_CODES, JOG_CODES, REGISTERS, SMILE_CODES, TONES)


def test_the_shipped_templates() -> None:
    assert available_templates() == ["ruth-coding", "tobi-only"]
    coding = load_template("ruth-coding")
    assert tuple(t.name for t in coding.tiers) == tier_names()
    assert coding.praat_names() == (
        "words phones tones breaks register brow brow_batons smile smile_batons jog "
        "jog_batons blinks", "tones breaks brow_batons smile_batons jog_batons blinks")


def test_vocabularies_are_those_of_the_engine() -> None:
    v = {name: voc for name, voc in load_template("ruth-coding").vocabularies().items()}
    assert v["tones"].values == tuple(label for label, _ in TOBI_TONES)
    assert v["tones"].values[:len(ACCENTS + TONES)] == ACCENTS + TONES
    assert v["breaks"].values == tuple(label for label, _ in BREAK_INDICES)
    assert all(is_break_index(b) for b in v["breaks"].values)
    assert dict(v["register"].entries) == REGISTERS
    assert dict(v["brow"].entries) == BROW_CODES
    assert v["brow_batons"].values == tuple(c + "*" for c in BROW_CODES)
    assert dict(v["smile"].entries) == SMILE_CODES
    assert dict(v["jog"].entries) == JOG_CODES and len(JOG_CODES) == 14
    assert dict(v["jog_batons"].entries) == {c + "*": m for c, m in JOG_CODES.items()}
    assert v["blinks"].values == ("blink",)
    tobi = load_template("tobi-only").vocabularies()
    assert tobi["tones"] == v["tones"] and tobi["breaks"] == v["breaks"]


@pytest.mark.parametrize("name", ["ruth-coding", "tobi-only"])
def test_generated_elan_templates_are_up_to_date(name: str) -> None:
    """Regenerate with `ruth template NAME -o corpora_templates/NAME.etf`."""
    template = load_template(name)
    expected = eaf_text(template.empty(0.0, 1.0), vocabularies=template.vocabularies(),
                        template=True, date=TEMPLATE_DATE,
                        eaf_path=TEMPLATE_DIR / f"{name}.etf")
    assert (TEMPLATE_DIR / f"{name}.etf").read_text("utf-8") == expected


@pytest.mark.parametrize("text, message", [
    ("name = 1\n[[tiers]\n", ":2: not valid TOML"),
    ('[[tiers]]\nname = "a"\ntype = "line"\n', "tier 'a' has type = 'line'; expected \"interval\" or \"point\""),
    ('[[tiers]]\nname = "a"\ntype = "point"\nvocabulary = "v"\n', "tier 'a' names vocabulary 'v', which is not defined"),
    ('[[tiers]]\nname = "a"\ntype = "point"\n[[tiers]]\nname = "a"\ntype = "point"\n', "given twice: ['a']"),
    ('[[tiers]]\nname = "a"\ntype = "point"\nvocabulary = "v"\n[vocabularies.v]\nentries = ["x"]\n',
     "vocabulary 'v': expected entries = [[\"value\", \"what it means\"], ...]"),
    ("name = 'x'\n", "expected [[tiers]] tables, one per tier"),
])
def test_bad_template_files(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "t.toml"
    path.write_text(text, "utf-8")
    with pytest.raises(TierFormatError) as caught:
        load_template(str(path))
    assert str(caught.value).startswith(str(path)) and message in str(caught.value)


def test_unknown_template_lists_the_known_ones() -> None:
    with pytest.raises(TierFormatError, match="no such template; expected one of ruth-coding, tobi-only"):
        load_template("nope")


def test_words_from_a_transcript() -> None:
    assert transcript_words('"Far greater," she said -- "than any!"') == \
        ["Far", "greater", "she", "said", "than", "any"]
    assert words_tier(["a", "b"], 1.0, 2.0, "even").items == (Interval(1.0, 1.5, "a"),
                                                              Interval(1.5, 2.0, "b"))
    assert words_tier(["a", "b"], 1.0, 2.0, "one").items == (Interval(1.0, 2.0, "a b"),)


def test_the_speech_is_found_between_silences() -> None:
    rate = 16000
    samples = np.zeros(rate * 2)
    samples[int(0.5 * rate):int(1.5 * rate)] = 0.3 * np.sin(np.arange(rate) * 0.2)
    start, end = speech_extent(samples, rate)
    assert start == pytest.approx(0.5, abs=0.011) and end == pytest.approx(1.5, abs=0.011)
    assert speech_extent(np.zeros(100), rate) == (0.0, 100 / rate)
    tierset = new_annotation(load_template("tobi-only"), 2.0, "hello world", "even", samples, rate)
    words = tierset.get("words")
    assert isinstance(words, IntervalTier) and [w.label for w in words.items] == ["hello", "world"]
    assert words.items[0].start == pytest.approx(0.5, abs=0.011)
    assert tierset.names == ("words", "tones", "breaks", "misc") and tierset.xmax == 2.0
