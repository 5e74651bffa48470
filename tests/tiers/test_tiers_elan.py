"""An EAF from ELAN keeps what it holds besides annotations (issue 8 item 4): linked media
(audio and video), participants, annotators, tier hierarchies, vocabularies, languages,
locales; written back, read by pympi and valid by ELAN's schema."""

from __future__ import annotations

import shutil
from dataclasses import replace
from pathlib import Path

import pympi
import xmlschema

from ruth_engine.tiers.eaf import eaf_text, load_eaf, parse_eaf, save_eaf
from ruth_engine.tiers.elan import linked_media
from ruth_engine.tiers.errors import TierError
from ruth_engine.tiers.model import Interval, IntervalTier, TierSet

ROOT = Path(__file__).resolve().parents[2]
INTERVIEW = ROOT / "tests" / "fixtures" / "eaf" / "interview.eaf"
SCHEMA = xmlschema.XMLSchema(str(ROOT / "tests" / "fixtures" / "schemas" / "EAFv3.0.xsd"))


def _errors(path: Path) -> list[str]:
    return [str(e) for e in SCHEMA.iter_errors(str(path))][:3]


def _corpus(tmp_path: Path) -> Path:
    """The interview EAF beside its (stand-in) video and audio, moved from where it was
    made: its absolute URLs point nowhere, its relative ones here."""
    shutil.copy(INTERVIEW, tmp_path / "interview.eaf")
    (tmp_path / "interview.mp4").write_bytes(b"video")
    (tmp_path / "interview.wav").write_bytes(b"audio")
    return tmp_path / "interview.eaf"


def test_elans_hierarchy_is_read_with_elans_times() -> None:
    tiers = load_eaf(INTERVIEW)
    assert tiers.names == ("words", "gloss", "morphs", "syllables", "head")
    assert tiers.get("gloss") == IntervalTier("gloss", (
        Interval(0.12, 0.48, "greeting"), Interval(0.9, 1.5, "friend-PL")))
    # a symbolic subdivision: equal parts of the parent, in PREVIOUS_ANNOTATION order
    assert tiers.get("morphs") == IntervalTier("morphs", (
        Interval(0.9, 1.2, "friend"), Interval(1.2, 1.5, "-s")))
    # a time subdivision's unaligned slot: where ELAN shows it, between its neighbours
    assert tiers.get("syllables") == IntervalTier("syllables", (
        Interval(0.12, 0.3, "hel"), Interval(0.3, 0.48, "lo")))


def test_the_linked_recording_and_footage_are_found(tmp_path: Path) -> None:
    eaf = _corpus(tmp_path)
    tiers = load_eaf(eaf)
    media = linked_media(tiers.elan)
    assert media.audio == tmp_path / "interview.wav"
    assert media.video == tmp_path / "interview.mp4"
    assert linked_media(load_eaf(INTERVIEW).elan).video is None  # not beside the fixture
    assert linked_media(None).audio is None


def test_what_elan_wrote_is_written_back(tmp_path: Path) -> None:
    eaf = _corpus(tmp_path)
    tiers = load_eaf(eaf)
    out = tmp_path / "out" / "again.eaf"
    out.parent.mkdir()
    save_eaf(tiers, out)
    assert _errors(out) == []
    assert load_eaf(out) == tiers
    e = pympi.Elan.Eaf(str(out))
    assert e.get_parameters_for_tier("words") == {
        "TIER_ID": "words", "LINGUISTIC_TYPE_REF": "orthography", "PARTICIPANT": "S1",
        "ANNOTATOR": "AC", "LANG_REF": "eng"}
    assert e.get_parameters_for_tier("gloss")["PARENT_REF"] == "words"
    assert e.linguistic_types["morph"]["CONSTRAINTS"] == "Symbolic_Subdivision"
    assert e.linguistic_types["syllable"]["CONSTRAINTS"] == "Time_Subdivision"
    assert e.linguistic_types["gesture"]["CONTROLLED_VOCABULARY_REF"] == "head-moves"
    _, entries, _ = e.controlled_vocabularies["head-moves"]
    assert sorted(v[0][0] for v, _ in entries.values()) == ["nod", "shake"]
    assert e.get_ref_annotation_data_for_tier("gloss")[0][2] == "greeting"
    assert "eng" in e.languages and e.locales
    urls = [(m["MIME_TYPE"], m["MEDIA_URL"], m.get("RELATIVE_MEDIA_URL"))
            for m in e.media_descriptors]
    assert urls == [("video/mp4", (tmp_path / "interview.mp4").as_uri(), "../interview.mp4"),
                    ("audio/x-wav", (tmp_path / "interview.wav").as_uri(), "../interview.wav")]
    assert linked_media(load_eaf(out).elan).video == tmp_path / "interview.mp4"
    assert e.header["MEDIA_FILE"] == "" and b"urn:nl-mpi-tools-elan-eaf" in out.read_bytes()
    assert b'AUTHOR="A. Coder"' in out.read_bytes()


def test_a_written_eaf_links_both_the_recording_and_the_footage(tmp_path: Path) -> None:
    tiers = TierSet(0.0, 1.0, (IntervalTier("words", (Interval(0.1, 0.5, "far"),)),))
    out = tmp_path / "take.eaf"
    save_eaf(tiers, out, media=tmp_path / "take.wav", video=tmp_path / "take.mp4")
    assert _errors(out) == []
    e = pympi.Elan.Eaf(str(out))
    assert [(m["MIME_TYPE"], m["RELATIVE_MEDIA_URL"]) for m in e.media_descriptors] == [
        ("audio/x-wav", "./take.wav"), ("video/mp4", "./take.mp4")]
    (tmp_path / "take.wav").write_bytes(b"")
    (tmp_path / "take.mp4").write_bytes(b"")
    media = linked_media(load_eaf(out).elan)
    assert (media.audio, media.video) == (tmp_path / "take.wav", tmp_path / "take.mp4")


def test_edits_keep_the_file_valid(tmp_path: Path) -> None:
    """A parent tier removed, a child retimed off its parent, a tier renamed: the EAF
    written is still valid; children that no longer fit become tiers of their own."""
    tiers = load_eaf(INTERVIEW)
    gloss = tiers.interval_tier("gloss")
    assert gloss is not None
    moved = IntervalTier("gloss", (Interval(0.13, 0.48, "greeting"),) + gloss.items[1:])
    edited = replace(tiers.with_tier(moved), tiers=tuple(
        t for t in tiers.with_tier(moved).tiers if t.name != "syllables"))
    out = tmp_path / "edited.eaf"
    save_eaf(edited, out)
    assert _errors(out) == []
    assert load_eaf(out) == edited
    e = pympi.Elan.Eaf(str(out))
    assert "PARENT_REF" not in e.get_parameters_for_tier("gloss")
    assert e.get_parameters_for_tier("morphs")["PARENT_REF"] == "words"
    no_words = replace(tiers, tiers=tuple(t for t in tiers.tiers if t.name != "words"))
    save_eaf(no_words, out)
    assert _errors(out) == [] and load_eaf(out) == no_words
    e = pympi.Elan.Eaf(str(out))
    assert all("PARENT_REF" not in e.get_parameters_for_tier(n) for n in e.get_tier_names())


def test_a_textgrid_made_coding_converted_to_eaf_gains_nothing_it_did_not_have() -> None:
    tiers = TierSet(0.0, 1.0, (IntervalTier("words", (Interval(0.1, 0.5, "far"),)),))
    back = parse_eaf(eaf_text(tiers).encode())
    assert back == tiers and back.elan is not None and back.elan.media == ()


def test_a_tier_of_ruths_own_never_takes_a_type_the_file_defines(tmp_path: Path) -> None:
    tiers = load_eaf(INTERVIEW)
    extra = tiers.with_tier(IntervalTier("gesture", (Interval(0.2, 0.3, "x"),)))
    out = tmp_path / "x.eaf"
    save_eaf(extra, out)
    assert _errors(out) == [] and load_eaf(out) == extra
    e = pympi.Elan.Eaf(str(out))
    assert e.get_parameters_for_tier("gesture")["LINGUISTIC_TYPE_REF"] == "ruth-gesture"
    assert e.get_parameters_for_tier("head")["LINGUISTIC_TYPE_REF"] == "gesture"


def test_broken_subdivision_chains_fall_back_to_document_order() -> None:
    text = INTERVIEW.read_text("utf-8")
    cycle = text.replace('ANNOTATION_ID="a6" ANNOTATION_REF="a3"',
                         'ANNOTATION_ID="a6" ANNOTATION_REF="a3" PREVIOUS_ANNOTATION="a7"')
    dangling = text.replace('PREVIOUS_ANNOTATION="a6"', 'PREVIOUS_ANNOTATION="a99"')
    for broken in (cycle, dangling):
        assert parse_eaf(broken.encode()).get("morphs") == IntervalTier("morphs", (
            Interval(0.9, 1.2, "-s"), Interval(1.2, 1.5, "friend")))


def test_an_unaligned_slot_without_an_aligned_one_after_it_is_refused() -> None:
    text = INTERVIEW.read_text("utf-8").replace(
        '<TIME_SLOT TIME_SLOT_ID="ts9" TIME_VALUE="1500"/>', '<TIME_SLOT TIME_SLOT_ID="ts9"/>')
    try:
        parse_eaf(text.encode(), "x.eaf")
    except TierError as exc:
        assert "time slot 'ts9' has no TIME_VALUE; only time-aligned annotations can be read" \
            in str(exc) and str(exc).startswith("x.eaf:")
    else:
        raise AssertionError("an unaligned last slot was read")
