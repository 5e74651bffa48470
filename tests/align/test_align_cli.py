"""`ruth align`, then `ruth still` and the schedule reader on what it wrote."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from ruth_engine.cli import main
from ruth_engine.pitch import load_tracks
from ruth_engine.schedule.io import load_schedule

pytestmark = pytest.mark.festival

DATA = Path(__file__).resolve().parent.parent / "fixtures" / "recordings"


def test_align_text_then_still(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    assert main(["align", str(DATA / "bobby.wav"), "--text", "Bobby ripped the ledger.",
                 "-o", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["bobby.wav", "schedule.json", "tracks.json"]
    assert (out / "bobby.wav").read_bytes() == (DATA / "bobby.wav").read_bytes()
    schedule = load_schedule(out / "schedule.json")
    assert schedule.audio == "bobby.wav" and len(schedule.phrases) == 1
    assert [w.text for w in schedule.words] == ["Bobby", "ripped", "the", "ledger"]
    assert schedule.actions == () and all(s.accent is None for s in schedule.syllables)
    assert set(load_tracks(out / "tracks.json")) == {"pitch", "intensity"}
    assert main(["still", str(out / "schedule.json"), "--at", "0.5", "-o",
                 str(tmp_path / "still.png"), "--size", "64x48"]) == 0
    assert (tmp_path / "still.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_align_markup_gives_actions(tmp_path: Path) -> None:
    markup = tmp_path / "mary.ruth"
    markup.write_text('((Mary ((accent "H*") (brow "1+2"))) (rolled) (the) '
                      '(barrel ((accent "H*") (tone "L-L%") (brow)))))\n'.replace(")))))", "))))"))
    out = tmp_path / "out"
    assert main(["align", str(DATA / "mary.wav"), "--markup", str(markup), "-o", str(out)]) == 0
    schedule = load_schedule(out / "schedule.json")
    assert [a.channel for a in schedule.actions] == ["brow"]
    assert [t.label for t in schedule.tones] == ["H*", "H*", "L-L%"]
    assert schedule.syllables[0].accent == "H*"


def test_wrong_transcript_exits_2_and_writes_nothing(tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    assert main(["align", str(DATA / "bobby.wav"), "--text", "Mary rolled the barrel.",
                 "-o", str(out)]) == 2
    assert "the transcript does not fit the recording" in capsys.readouterr().err
    assert not out.exists()


def test_truncated_recording_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    cut = tmp_path / "cut.wav"
    cut.write_bytes((DATA / "bobby.wav").read_bytes()[:5000])
    assert main(["align", str(cut), "--text", "Bobby", "-o", str(tmp_path / "o")]) == 2
    assert "cut.wav: the WAV file is truncated" in capsys.readouterr().err


def test_align_the_soundtrack_of_a_copy_named_like_an_output(tmp_path: Path) -> None:
    shutil.copy(DATA / "damon_set_test.wav", tmp_path / "damon.wav")
    out = tmp_path / "out"
    assert main(["align", str(tmp_path / "damon.wav"), "--text", "Damon fried the omelet",
                 "-o", str(out), ]) == 0
    assert load_schedule(out / "schedule.json").audio == "damon.wav"


def test_align_with_a_textgrid_words_tier(tmp_path: Path) -> None:
    out = tmp_path / "out"
    assert main(["align", str(DATA / "damon_set_test.wav"), "--textgrid",
                 str(DATA / "damon_set_test.TextGrid"), "-o", str(out)]) == 0
    assert [w.text for w in load_schedule(out / "schedule.json").words] == [
        "damon", "fried", "the", "omelet"]


def test_align_with_a_praat_word_tier_of_another_name(tmp_path: Path) -> None:
    """praatio's bobby_words.TextGrid calls its tiers "word" and "phrase"."""
    out = tmp_path / "out"
    assert main(["align", str(DATA / "bobby.wav"), "--textgrid",
                 str(DATA / "bobby_words.TextGrid"), "-o", str(out)]) == 0
    assert [w.text.lower() for w in load_schedule(out / "schedule.json").words] == [
        "bobby", "ripped", "the", "ledger"]


def test_align_with_a_coded_textgrid_keeps_its_annotations(tmp_path: Path) -> None:
    """A TextGrid with ToBI and brow tiers (here written by ruth convert) rides on the words."""
    coded = tmp_path / "coded"
    markup = tmp_path / "bobby.ruth"
    markup.write_text('((Bobby ((accent "H*") (brow "1+2")))\n (ripped ((accent "H*") (tone "L-")))'
                      '\n (the ())\n (ledger ((accent "L+H*") (tone "L-L%") (brow) (blink))))\n')
    assert main(["align", str(DATA / "bobby.wav"), "--markup", str(markup), "-o", str(coded)]) == 0
    grid = tmp_path / "bobby.TextGrid"
    assert main(["convert", str(coded / "schedule.json"), str(grid)]) == 0
    out = tmp_path / "out"
    assert main(["align", str(DATA / "bobby.wav"), "--textgrid", str(grid), "-o", str(out)]) == 0
    schedule = load_schedule(out / "schedule.json")
    assert sorted(a.label for a in schedule.actions) == ["1+2", "blink"]
    assert [p.register for p in schedule.phrases] == ["H", "H"]
