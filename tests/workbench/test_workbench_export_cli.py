"""``ruth-workbench --export OUT FILE`` as a coder would check a conversion without a
person: a TextGrid made beside a real recording (praatio's bobby.wav) with boundaries
moved, points at the coder's own times, full-inventory ToBI labels and tiers of its own is
opened as the window would open it (recording mode, the real aligner) and written again:
TextGrid -> TextGrid exactly (Praat reads it), TextGrid -> EAF -> TextGrid to the
millisecond, and an EAF whose media descriptor names a recording elsewhere opens it."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import parselmouth
import pytest

from ruth_engine.tiers.eaf import load_eaf
from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier, TierSet
from ruth_engine.tiers.textgrid import load_textgrid, save_textgrid

pytestmark = pytest.mark.festival  # the real aligner uses Festival's lexicon
RECORDINGS = Path(__file__).resolve().parents[1] / "fixtures" / "recordings"


def coding(folder: Path) -> Path:
    """bobby.wav coded by hand: its MFA words, a boundary moved 7.3 ms, an H* at 0.2013 s,
    an uncertain X*? and a break 4p, a brow raise starting 0.1 ms past a word, and two tiers
    of the coder's own."""
    words = load_textgrid(RECORDINGS / "bobby_words.TextGrid").interval_tier("word")
    assert words is not None
    items = [Interval(w.start, w.end, w.label.lower()) for w in words.items]
    items[1] = Interval(items[1].start, items[1].end + 0.0073, items[1].label)
    items[2] = Interval(items[2].start + 0.0073, items[2].end, items[2].label)
    tiers = TierSet(0.0, 1.2, (
        IntervalTier("words", tuple(items)),
        PointTier("tones", (Point(0.2013, "H*"), Point(0.8123, "X*?"),
                            Point(items[-1].end - 0.0042, "L-L%"))),
        PointTier("breaks", (Point(items[1].end, "1"), Point(items[-1].end, "4p"))),
        IntervalTier("brow", (Interval(items[0].start + 0.0001, items[2].end, "1+2"),)),
        IntervalTier("gesture", (Interval(0.05, 0.52, "beat"), Interval(0.6, 1.1, "hold"))),
        PointTier("notes", (Point(0.33, "creak?"),)),
    ))
    shutil.copy(RECORDINGS / "bobby.wav", folder / "take.wav")
    path = folder / "take.TextGrid"
    save_textgrid(tiers, path)
    return path


def export(source: Path, out: Path, env: dict[str, str]) -> subprocess.CompletedProcess[str]:
    run = subprocess.run([sys.executable, "-m", "workbench", "--export", str(out), str(source)],
                         capture_output=True, text=True, timeout=240, env=env)
    assert run.returncode == 0, run.stdout + run.stderr
    return run


@pytest.fixture
def env(tmp_path: Path) -> dict[str, str]:
    return dict(os.environ, RUTH_WORKBENCH_STATE_DIR=str(tmp_path / "state"),
                QT_QPA_PLATFORM="offscreen")


def test_textgrid_to_textgrid_keeps_every_tier_label_and_time(tmp_path: Path, env) -> None:  # type: ignore[no-untyped-def]
    source = coding(tmp_path)
    out = tmp_path / "out.TextGrid"
    run = export(source, out, env)
    assert "coded times" in run.stdout
    before, after = load_textgrid(source), load_textgrid(out)
    for tier in before.tiers:
        assert after.get(tier.name) == tier, tier.name
    assert after.get("phones") is not None  # the aligner's phones, added
    grid = parselmouth.read(str(out))  # Praat reads it
    assert isinstance(grid, parselmouth.TextGrid)


def test_textgrid_to_eaf_to_textgrid_to_the_millisecond(tmp_path: Path, env) -> None:  # type: ignore[no-untyped-def]
    source = coding(tmp_path)
    eaf = tmp_path / "take.eaf"
    export(source, eaf, env)
    assert "take.wav" in eaf.read_text("utf-8")  # the EAF links the recording
    (tmp_path / "take.TextGrid").rename(tmp_path / "original.TextGrid")
    back = tmp_path / "back.TextGrid"
    export(eaf, back, env)  # the EAF opened beside its recording, as the window opens it
    before, after = load_textgrid(tmp_path / "original.TextGrid"), load_textgrid(back)
    for tier in before.tiers:
        got = after.get(tier.name)
        assert got is not None and [i.label for i in got.items] == \
            [i.label for i in tier.items], tier.name
        for a, b in zip(tier.items, got.items):
            if isinstance(a, Interval) and isinstance(b, Interval):
                assert abs(a.start - b.start) <= 0.0005 and abs(a.end - b.end) <= 0.0005
            elif isinstance(a, Point) and isinstance(b, Point):
                assert abs(a.time - b.time) <= 0.0005


def test_an_eaf_opens_the_recording_its_media_descriptor_names(tmp_path: Path, env) -> None:  # type: ignore[no-untyped-def]
    source = coding(tmp_path)
    media = tmp_path / "audio"
    media.mkdir()
    (tmp_path / "take.wav").rename(media / "session9.wav")
    from ruth_engine.tiers.eaf import save_eaf

    codings = tmp_path / "codings"
    codings.mkdir()
    eaf = codings / "coderA.eaf"
    save_eaf(load_textgrid(source), eaf, media=media / "session9.wav")
    out = tmp_path / "coderA.ruthwb"
    run = export(eaf, out, env)
    assert "coded times" in run.stdout  # recording mode, not Festival
    saved = out.read_text("utf-8")
    assert '"mode": "recording"' in saved and "session9.wav" in saved
    from workbench.docfile import load_document

    kept = load_document(out).tiers
    assert kept is not None
    for tier in load_eaf(eaf).tiers:  # the document holds what the EAF holds, exactly
        assert kept.get(tier.name) == tier, tier.name


def test_an_elan_corpus_file_comes_back_with_its_participants_parents_and_vocabularies(tmp_path: Path, env) -> None:  # type: ignore[no-untyped-def]
    """An EAF from an ELAN corpus (words only, no prosody, its media not on this machine):
    nothing can be spoken, and still every tier, participant, parent tier, controlled
    vocabulary and media descriptor is written back."""
    import pympi

    source = tmp_path / "interview.eaf"
    shutil.copy(Path(__file__).resolve().parents[1] / "fixtures" / "eaf" / "interview.eaf",
                source)
    out = tmp_path / "out.eaf"
    run = export(source, out, env)
    assert "no speech" in run.stderr and "no pitch accent" in run.stderr  # said, not hidden
    before, after = load_eaf(source), load_eaf(out)
    assert after.names == before.names
    for tier in before.tiers:
        assert after.get(tier.name) == tier, tier.name
    a, b = pympi.Elan.Eaf(str(source)), pympi.Elan.Eaf(str(out))
    for name in a.get_tier_names():
        assert a.tiers[name][2] == b.tiers[name][2], name  # PARTICIPANT, PARENT_REF, ...
    assert a.controlled_vocabularies.keys() == b.controlled_vocabularies.keys()
    assert [m["MEDIA_URL"] for m in a.media_descriptors] == \
        [m["MEDIA_URL"] for m in b.media_descriptors]


def test_the_coders_name_for_the_words_tier_comes_back(tmp_path: Path, env) -> None:  # type: ignore[no-untyped-def]
    """A coding whose words tier is called "word" (praatio's, MFA's "words" aside): the
    window works on it as the words, and what is written calls it "word" again."""
    source = coding(tmp_path)
    tiers = load_textgrid(source)
    renamed = TierSet(tiers.xmin, tiers.xmax, tuple(
        IntervalTier("word", t.items) if t.name == "words" else t for t in tiers.tiers))
    save_textgrid(renamed, source)
    for out in (tmp_path / "out.TextGrid", tmp_path / "out.eaf"):
        export(source, out, env)
        after = load_textgrid(out) if out.suffix == ".TextGrid" else load_eaf(out)
        assert after.get("words") is None, out.name
        word = after.interval_tier("word")
        assert word is not None and [i.label for i in word.items] == \
            [i.label for i in renamed.interval_tier("word").items]  # type: ignore[union-attr]
    grid = load_textgrid(tmp_path / "out.TextGrid")
    for tier in renamed.tiers:
        assert grid.get(tier.name) == tier, tier.name
