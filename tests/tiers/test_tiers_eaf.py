"""ELAN EAF: our round trip (to the millisecond), pympi-ling reading what we write, the
EAF 3.0 structure (checked here: ELAN's EAF_v3.0.xsd is not shipped with pympi-ling and
is not kept in this repository), and malformed files named by line."""

from __future__ import annotations

import re
from pathlib import Path

import pympi
import pytest
from hypothesis import example, given, settings
from tiers_strategies import tiersets

from ruth_engine.tiers.eaf import Node, eaf_text, load_eaf, parse_eaf, parse_xml, save_eaf
from ruth_engine.tiers.errors import TierError, TierFormatError
from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier, TierSet
from ruth_engine.tiers.vocabulary import Vocabulary

TONES = Vocabulary("tobi-tones", "ToBI tones", (("H*", "high"), ("L-L%", "fall")))
SAMPLE = TierSet(0.0, 2.5, (
    IntervalTier("words", (Interval(0.2, 0.7, "far"), Interval(0.7, 1.3, "ñandú <&>"))),
    PointTier("tones", (Point(0.4, "H*"), Point(1.3, "L-L%"))),
    PointTier("blinks"),
))

# ANNOTATION_DOCUMENT's children in the order EAF 3.0 prescribes, each any number of times
# except HEADER and TIME_ORDER (exactly once).
ORDER = ("LICENSE", "HEADER", "TIME_ORDER", "TIER", "LINGUISTIC_TYPE", "LOCALE", "LANGUAGE",
         "CONSTRAINT", "CONTROLLED_VOCABULARY", "LEXICON_REF", "EXTERNAL_REF")
DATE_TIME = re.compile(r"^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d(\.\d+)?(Z|[+-]\d\d:\d\d)?$")
NCNAME = re.compile(r"^[A-Za-z_][\w.-]*$")


def eaf_structure_problems(data: bytes) -> list[str]:
    """What breaks EAF 3.0's schema: element order, required attributes, IDs and the
    references (keys and keyrefs) between time slots, annotations, tiers, types and CVs."""
    root = parse_xml(data, "<eaf>")
    problems: list[str] = []
    tags = [c.tag for c in root.children]
    if root.tag != "ANNOTATION_DOCUMENT" or [t for t in tags if t not in ORDER]:
        problems.append(f"unexpected elements: {root.tag} {tags}")
    ranks = [ORDER.index(t) for t in tags if t in ORDER]
    if ranks != sorted(ranks) or tags.count("HEADER") != 1 or tags.count("TIME_ORDER") != 1:
        problems.append(f"children out of order: {tags}")
    need(problems, root, "DATE", "FORMAT", "VERSION")
    if not DATE_TIME.match(root.attrs.get("DATE", "")):
        problems.append(f"DATE {root.attrs.get('DATE')!r} is not an xsd:dateTime")
    header = root.all("HEADER")[0]
    need(problems, header, "TIME_UNITS")
    for media in header.all("MEDIA_DESCRIPTOR"):
        need(problems, media, "MEDIA_URL", "MIME_TYPE")
    slots = {}
    for slot in root.all("TIME_ORDER")[0].all("TIME_SLOT"):
        need(problems, slot, "TIME_SLOT_ID")
        slots[slot.attrs.get("TIME_SLOT_ID")] = slot.attrs.get("TIME_VALUE")
    ids = list(slots) + [a.attrs.get("ANNOTATION_ID") for t in root.all("TIER")
                         for an in t.all("ANNOTATION") for a in an.children]
    if len(set(ids)) != len(ids) or not all(i and NCNAME.match(i) for i in ids):
        problems.append("xsd:ID values are not unique NCNames")
    if not all(v is None or v.isdigit() for v in slots.values()):
        problems.append("TIME_VALUE must be a non-negative integer")
    types = {t.attrs.get("LINGUISTIC_TYPE_ID"): t for t in root.all("LINGUISTIC_TYPE")}
    cvs = {c.attrs.get("CV_ID"): c for c in root.all("CONTROLLED_VOCABULARY")}
    langs = {lang.attrs.get("LANG_ID") for lang in root.all("LANGUAGE")}
    tier_ids = [t.attrs.get("TIER_ID") for t in root.all("TIER")]
    if len(set(tier_ids)) != len(tier_ids):
        problems.append("TIER_IDs are not unique")
    for tier in root.all("TIER"):
        need(problems, tier, "TIER_ID", "LINGUISTIC_TYPE_REF")
        if tier.attrs.get("LINGUISTIC_TYPE_REF") not in types:
            problems.append(f"tier {tier.attrs.get('TIER_ID')} names no linguistic type")
        for annotation in tier.all("ANNOTATION"):
            problems += annotation_problems(annotation, slots)
    for ltype in types.values():
        need(problems, ltype, "LINGUISTIC_TYPE_ID")
        ref = ltype.attrs.get("CONTROLLED_VOCABULARY_REF")
        if ref is not None and ref not in cvs:
            problems.append(f"linguistic type refers to a missing CV {ref}")
    for cv in cvs.values():
        for entry in cv.all("CV_ENTRY_ML"):
            need(problems, entry, "CVE_ID")
            for value in entry.all("CVE_VALUE"):
                if value.attrs.get("LANG_REF") not in langs:
                    problems.append("CVE_VALUE refers to an undeclared LANGUAGE")
    return problems


def annotation_problems(annotation: Node, slots: dict[str | None, str | None]) -> list[str]:
    if len(annotation.children) != 1 or annotation.children[0].tag != "ALIGNABLE_ANNOTATION":
        return ["ANNOTATION must hold one ALIGNABLE_ANNOTATION"]
    inner = annotation.children[0]
    problems = [f"annotation refers to a missing time slot {inner.attrs.get(r)}"
                for r in ("TIME_SLOT_REF1", "TIME_SLOT_REF2") if inner.attrs.get(r) not in slots]
    if [c.tag for c in inner.children] != ["ANNOTATION_VALUE"]:
        problems.append("ALIGNABLE_ANNOTATION must hold one ANNOTATION_VALUE")
    return problems


def need(problems: list[str], node: Node, *names: str) -> None:
    problems += [f"<{node.tag}> lacks {n}" for n in names if n not in node.attrs]


@settings(max_examples=150, deadline=None)  # timing varies on a loaded machine
@given(tiersets(ms_grid=True))
@example(TierSet(0.0, 0.001, (IntervalTier("-points", ()),)))  # read back as points once
def test_round_trip_to_the_millisecond(tierset: TierSet) -> None:
    data = eaf_text(tierset).encode("utf-8")
    assert parse_eaf(data) == tierset
    assert eaf_structure_problems(data) == []


def test_finer_times_are_rounded_and_collisions_refused() -> None:
    rounded = parse_eaf(eaf_text(TierSet(0.0, 1.0, (PointTier("p", (Point(0.1234, "a"),)),)))
                        .encode())
    assert rounded.get("p") == PointTier("p", (Point(0.123, "a"),))
    with pytest.raises(TierError, match="shorter than EAF's 1 ms"):
        eaf_text(TierSet(0.0, 1.0, (IntervalTier("i", (Interval(0.1, 0.1004, "a"),)),)))
    with pytest.raises(TierError, match="comes within 1 ms of the item before it"):
        eaf_text(TierSet(0.0, 1.0, (PointTier("p", (Point(0.1, "a"), Point(0.1004, "b"))),)))
    with pytest.raises(TierError, match="which XML \\(and so EAF\\) cannot hold"):
        eaf_text(TierSet(0.0, 1.0, (PointTier("p", (Point(0.1, "a\x01"),)),)))


def test_pympi_reads_what_we_write(tmp_path: Path) -> None:
    path, audio = tmp_path / "sample.eaf", tmp_path / "media" / "speech.wav"
    save_eaf(SAMPLE, path, media=audio, vocabularies={"tones": TONES})
    eaf = pympi.Elan.Eaf(str(path))
    assert list(eaf.get_tier_names()) == ["words", "tones", "blinks"]
    assert eaf.get_annotation_data_for_tier("words") == [(200, 700, "far"),
                                                         (700, 1300, "ñandú <&>")]
    assert eaf.get_annotation_data_for_tier("tones") == [(400, 401, "H*"), (1300, 1301, "L-L%")]
    assert eaf.get_parameters_for_tier("tones")["LINGUISTIC_TYPE_REF"] == "tones-points"
    assert eaf.linguistic_types["tones-points"]["CONTROLLED_VOCABULARY_REF"] == "tobi-tones"
    _, entries, _ = eaf.controlled_vocabularies["tobi-tones"]
    assert [values[0][0] for values, _ in entries.values()] == ["H*", "L-L%"]
    media = eaf.media_descriptors[0]
    assert media["MIME_TYPE"] == "audio/x-wav" and media["RELATIVE_MEDIA_URL"] == "./media/speech.wav"
    assert media["MEDIA_URL"] == audio.resolve().as_uri()
    assert eaf_structure_problems(path.read_bytes()) == []
    assert load_eaf(path) == SAMPLE


def test_we_read_what_pympi_writes_including_symbolic_tiers(tmp_path: Path) -> None:
    eaf = pympi.Elan.Eaf()
    eaf.add_tier("words")
    eaf.add_annotation("words", 100, 600, "hello")
    eaf.add_annotation("words", 600, 900, "")  # an empty annotation is a gap
    eaf.add_linguistic_type("gloss", "Symbolic_Association", False)
    eaf.add_tier("gloss", ling="gloss", parent="words")
    eaf.add_ref_annotation("gloss", "words", 300, "greeting")
    eaf.remove_tier("default")
    path = tmp_path / "pympi.eaf"
    eaf.to_file(str(path))
    assert load_eaf(path) == TierSet(0.0, 0.9, (
        IntervalTier("words", (Interval(0.1, 0.6, "hello"),)),
        IntervalTier("gloss", (Interval(0.1, 0.6, "greeting"),))))


def test_a_template_has_tiers_and_vocabularies_but_no_annotations() -> None:
    data = eaf_text(SAMPLE, vocabularies={"tones": TONES}, template=True).encode()
    assert eaf_structure_problems(data) == []
    root = parse_xml(data, "<etf>")
    assert [t.attrs["TIER_ID"] for t in root.all("TIER")] == ["words", "tones", "blinks"]
    assert all(not t.children for t in root.all("TIER")) and not root.all("TIME_ORDER")[0].children
    assert b"ruth:xmax" not in data


GOOD = ('<?xml version="1.0" encoding="UTF-8"?>\n<ANNOTATION_DOCUMENT FORMAT="3.0" VERSION="3.0">\n'
        '<HEADER TIME_UNITS="milliseconds"/>\n<TIME_ORDER>\n'
        '<TIME_SLOT TIME_SLOT_ID="ts1" TIME_VALUE="10"/>\n<TIME_SLOT TIME_SLOT_ID="ts2" TIME_VALUE="500"/>\n'
        '</TIME_ORDER>\n<TIER TIER_ID="w" LINGUISTIC_TYPE_REF="t">\n<ANNOTATION>\n'
        '<ALIGNABLE_ANNOTATION ANNOTATION_ID="a1" TIME_SLOT_REF1="ts1" TIME_SLOT_REF2="ts2">\n'
        '<ANNOTATION_VALUE>x</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION>\n</ANNOTATION>\n</TIER>\n'
        '</ANNOTATION_DOCUMENT>\n')


@pytest.mark.parametrize("text, message", [
    (GOOD.replace("</TIER>", ""), ":14: not well-formed XML (mismatched tag, column 3); expected an ELAN .eaf file"),
    ('<?xml version="1.0"?>\n<TextGrid/>\n', ":2: the document element is <TextGrid>; expected <ANNOTATION_DOCUMENT>"),
    (GOOD.replace('TIME_SLOT_REF2="ts2"', 'TIME_SLOT_REF2="ts9"'), ":10: TIME_SLOT_REF2 'ts9' names no TIME_SLOT in <TIME_ORDER>"),
    (GOOD.replace('TIME_VALUE="500"', 'TIME_VALUE="5.5"'), ":6: TIME_VALUE '5.5' is not a whole number of milliseconds"),
    (GOOD.replace(' TIER_ID="w"', ""), ":8: <TIER> has no TIER_ID attribute"),
    (GOOD.replace('TIME_VALUE="10"', 'TIME_VALUE="900"'), ":8: interval tier 'w': interval 1 [0.9, 0.5] 'x' must have finite times"),
    (GOOD.replace("<TIME_ORDER>", "<TIME_ORDER>\n<TIME_SLOT TIME_SLOT_ID=\"ts0\"/>")
         .replace('REF1="ts1"', 'REF1="ts0"'), "time slot 'ts0' has no TIME_VALUE"),
    (GOOD.replace("<ANNOTATION_VALUE>", "<REF_ANNOTATION/><ANNOTATION_VALUE>")
         .replace("<ALIGNABLE_ANNOTATION ", "<FOO ").replace("</ALIGNABLE_ANNOTATION>", "</FOO>"),
     "<FOO> inside <ANNOTATION>; expected <ALIGNABLE_ANNOTATION> or <REF_ANNOTATION>"),
])
def test_malformed_eaf_names_file_line_and_expectation(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "bad.eaf"
    path.write_text(text, "utf-8")
    with pytest.raises(TierFormatError) as caught:
        load_eaf(path)
    assert str(caught.value).startswith(str(path))
    assert message in str(caught.value)


def test_a_foreign_file_spans_zero_to_its_last_time() -> None:
    assert parse_eaf(GOOD.encode()) == TierSet(0.0, 0.5, (IntervalTier("w", (Interval(0.01, 0.5, "x"),)),))
