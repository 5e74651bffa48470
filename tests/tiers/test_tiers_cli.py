"""`ruth convert` and `ruth template` as a user runs them: real processes."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import parselmouth
import pympi
import pytest
import soundfile
from parselmouth.praat import call

from ruth_engine.markup.reader import read_markup
from ruth_engine.schedule.io import load_schedule
from ruth_engine.tiers.eaf import load_eaf
from ruth_engine.tiers.textgrid import load_textgrid

REPO = Path(__file__).resolve().parents[2]
FIGURE6 = REPO / "examples" / "figure6.ruth"
GOLDEN = REPO / "tests" / "golden" / "schedule" / "figure6.kal.schedule.json"


def ruth(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "ruth_engine", *args], capture_output=True,
                          text=True, timeout=120)


def test_schedule_to_textgrid_eaf_and_markup(tmp_path: Path) -> None:
    schedule = tmp_path / "fig6.json"
    schedule.write_text(GOLDEN.read_text())
    (tmp_path / "speech.wav").write_bytes(b"")  # the media the EAF points at
    grid, eaf, markup = tmp_path / "fig6.TextGrid", tmp_path / "fig6.eaf", tmp_path / "fig6.ruth"
    result = ruth("convert", str(schedule), str(grid))
    assert result.returncode == 0, result.stderr
    assert "ruth: warning: tiers keep words, phones, tones" in result.stderr
    assert call(parselmouth.read(str(grid)), "Get tier name", 1) == "words"
    result = ruth("convert", str(schedule), str(eaf))
    assert result.returncode == 0 and "EAF keeps times to the millisecond" in result.stderr
    doc = pympi.Elan.Eaf(str(eaf))
    assert doc.media_descriptors[0]["RELATIVE_MEDIA_URL"] == "./speech.wav"
    assert doc.linguistic_types["jog"]["CONTROLLED_VOCABULARY_REF"] == "jog-codes"
    result = ruth("convert", str(grid), str(markup))
    assert result.returncode == 0 and "markup keeps only the words" in result.stderr
    words = read_markup(markup).words
    assert [w.text for w in words][:2] == ["far", "greater"]
    assert words[0].value("jog") == "TR" and words[4].value("jog") == "D*"
    result = ruth("convert", str(eaf), str(tmp_path / "again.TextGrid"))
    assert result.returncode == 0, result.stderr
    assert load_textgrid(tmp_path / "again.TextGrid").names == load_eaf(eaf).names


@pytest.mark.parametrize("args, message", [
    (["x.ruth", "y.txt"], "y.txt: unknown kind of file; expected a name ending in .ruth, .TextGrid, .eaf, .json"),
    (["missing.TextGrid", "y.ruth"], "missing.TextGrid: cannot read the TextGrid"),
])
def test_convert_bad_input_exits_2(tmp_path: Path, args: list[str], message: str) -> None:
    (tmp_path / "x.ruth").write_text("((a))")
    result = ruth("convert", *[str(tmp_path / a) for a in args])
    assert result.returncode == 2 and message in result.stderr


def test_convert_malformed_textgrid_exits_2(tmp_path: Path) -> None:
    bad = tmp_path / "bad.TextGrid"
    bad.write_text('File type = "ooTextFile"\nObject class = "TextGrid"\nxmin = 0\n')
    result = ruth("convert", str(bad), str(tmp_path / "out.eaf"))
    assert result.returncode == 2
    assert f"ruth: error: {bad}:3: the file ends where the TextGrid's xmax was expected" in result.stderr
    assert not (tmp_path / "out.eaf").exists()


@pytest.mark.festival
def test_markup_to_tiers_goes_through_synthesis(tmp_path: Path) -> None:
    grid = tmp_path / "fig6.TextGrid"
    result = ruth("convert", str(FIGURE6), str(grid), "--voice", "kal")
    assert result.returncode == 0, result.stderr
    assert "times come from Festival synthesis (kal)" in result.stderr
    assert (tmp_path / "fig6.wav").exists()
    tiers = load_textgrid(grid)
    assert [i.label for i in tiers.get("words").items][-1] == "discovered"  # type: ignore[union-attr]
    result = ruth("convert", str(grid), str(tmp_path / "back.json"))
    assert result.returncode == 0, result.stderr
    schedule = load_schedule(tmp_path / "back.json")
    assert schedule.audio == "back.wav" and len(schedule.phrases) == 3


def _wav(path: Path, seconds: float = 1.5) -> None:
    rate = 16000
    samples = np.zeros(int(seconds * rate))
    samples[int(0.3 * rate):int(1.2 * rate)] = 0.2 * np.sin(np.arange(int(0.9 * rate)) * 0.3)
    soundfile.write(str(path), samples, rate)


def test_template_textgrid_with_words_and_eaf_with_vocabularies(tmp_path: Path) -> None:
    audio = tmp_path / "rec.wav"
    _wav(audio)
    grid, eaf = tmp_path / "rec.TextGrid", tmp_path / "rec.eaf"
    result = ruth("template", "ruth-coding", str(audio), "-o", str(grid), "--text", "far greater")
    assert result.returncode == 0, result.stderr
    praat = parselmouth.read(str(grid))
    assert call(praat, "Get number of tiers") == 12
    assert call(praat, "Get end time") == pytest.approx(1.5)
    assert call(praat, "Get label of interval", 1, 2) == "far"
    assert call(praat, "Get start time of interval", 1, 2) == pytest.approx(0.3, abs=0.011)
    result = ruth("template", "tobi-only", str(audio), "-o", str(eaf), "--spread", "one",
                  "--text", "far greater")
    assert result.returncode == 0, result.stderr
    doc = pympi.Elan.Eaf(str(eaf))
    assert list(doc.get_tier_names()) == ["words", "tones", "breaks", "misc"]
    assert [a[2] for a in doc.get_annotation_data_for_tier("words")] == ["far greater"]
    assert doc.linguistic_types["tones-points"]["CONTROLLED_VOCABULARY_REF"] == "tobi-tones"
    assert load_eaf(eaf).xmax == pytest.approx(1.5)


@pytest.mark.parametrize("args, message", [
    (["nope", "rec.wav", "-o", "x.eaf"], "nope: no such template; expected one of ruth-coding, tobi-only"),
    (["ruth-coding", "-o", "x.TextGrid"], "give the AUDIO file"),
    (["ruth-coding", "rec.wav", "-o", "x.txt"], "expected an output name ending in .TextGrid, .eaf or .etf"),
    (["ruth-coding", "noise.wav", "-o", "x.eaf"], "noise.wav: cannot read the audio"),
])
def test_template_bad_input_exits_2(tmp_path: Path, args: list[str], message: str) -> None:
    _wav(tmp_path / "rec.wav")
    (tmp_path / "noise.wav").write_bytes(b"RIFF....WAVEjunk")
    full = [a if a.startswith("-") or a in ("nope", "ruth-coding") else str(tmp_path / a)
            for a in args]
    result = ruth("template", *full)
    assert result.returncode == 2, result.stderr
    assert message in result.stderr
