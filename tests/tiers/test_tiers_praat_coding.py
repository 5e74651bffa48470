"""A coding made in Praat itself (boundaries at the coder's times, points and spans of their
own, the full ToBI inventory, a tier of their own, a non-ASCII label so that Praat writes
UTF-16), converted TextGrid -> EAF -> TextGrid by `ruth convert`: every tier, label and time
comes out as it went in, to the millisecond EAF holds, as Praat reads it."""

from __future__ import annotations

from pathlib import Path

import parselmouth
import pytest
from parselmouth.praat import call

from ruth_engine.cli import main
from ruth_engine.tiers.eaf import load_eaf
from ruth_engine.tiers.textgrid import load_textgrid

DATA = Path(__file__).resolve().parents[1] / "fixtures" / "recordings"

WORDS = [(0.065, "Bobby"), (0.412, "ripped"), (0.658, "the"), (0.741, "ledger"), (1.117, "")]
TONES = [(0.201, "H*"), (0.52, "X*?"), (0.658, "!H-"), (0.85, "L+H*"), (0.9, "HiF0"),
         (1.117, "L-L%")]
BREAKS = [(0.412, "1"), (0.658, "3-"), (1.117, "4p")]
BROW = [(0.05, "1+2"), (0.7, "")]
NOTES = [(0.3, "laughs – quietly"), (0.5, "")]


def praat_coding(path: Path) -> None:
    """Made with Praat's own commands, as a coder in Praat would."""
    sound = parselmouth.Sound(str(DATA / "bobby.wav"))
    grid = call(sound, "To TextGrid", "words tones breaks brow notes", "tones breaks")
    for tier, marks in ((1, WORDS), (4, BROW), (5, NOTES)):
        for k, (time, label) in enumerate(marks):
            call(grid, "Insert boundary", tier, time)
            if label:
                call(grid, "Set interval text", tier, k + 2, label)
    for tier, points in ((2, TONES), (3, BREAKS)):
        for time, label in points:
            call(grid, "Insert point", tier, time, label)
    call(grid, "Save as text file", str(path))


def praat_view(path: Path) -> list[tuple[str, list[tuple[float, float, str]]]]:
    grid = parselmouth.read(str(path))
    out = []
    for n in range(1, int(call(grid, "Get number of tiers")) + 1):
        name = call(grid, "Get tier name", n)
        if call(grid, "Is interval tier", n):
            items = [(call(grid, "Get start time of interval", n, i),
                      call(grid, "Get end time of interval", n, i),
                      call(grid, "Get label of interval", n, i))
                     for i in range(1, int(call(grid, "Get number of intervals", n)) + 1)]
            items = [i for i in items if i[2].strip()]
        else:
            items = [(call(grid, "Get time of point", n, i),) * 2 +
                     (call(grid, "Get label of point", n, i),)
                     for i in range(1, int(call(grid, "Get number of points", n)) + 1)]
        out.append((name, items))
    return out


def test_praat_coding_through_eaf_and_back(tmp_path: Path) -> None:
    coded = tmp_path / "coded.TextGrid"
    praat_coding(coded)
    assert coded.read_bytes()[:2] in (b"\xff\xfe", b"\xfe\xff")  # Praat wrote UTF-16
    eaf, back = tmp_path / "coded.eaf", tmp_path / "back.TextGrid"
    assert main(["convert", str(coded), str(eaf)]) == 0
    assert main(["convert", str(eaf), str(back)]) == 0
    before, after = praat_view(coded), praat_view(back)
    assert [n for n, _ in after] == ["words", "tones", "breaks", "brow", "notes"]
    for (name, items), (_, again) in zip(before, after):
        assert [i[2] for i in again] == [i[2] for i in items], name
        assert all(abs(a - b) <= 0.0005 for i, j in zip(items, again) for a, b in zip(i[:2], j[:2])), name
    # every coder's time here is a whole millisecond: EAF keeps them exactly
    assert load_textgrid(back) == load_textgrid(coded)
    assert load_eaf(eaf) == load_textgrid(coded)


@pytest.mark.festival
def test_praat_coding_aligned_keeps_every_coded_time(tmp_path: Path) -> None:
    from ruth_engine.schedule.io import load_schedule

    coded = tmp_path / "coded.TextGrid"
    praat_coding(coded)
    out = tmp_path / "out"
    assert main(["align", str(DATA / "bobby.wav"), "--textgrid", str(coded), "-o", str(out)]) == 0
    original, written = load_textgrid(coded), load_textgrid(out / "coding.TextGrid")
    assert written.names == original.names + ("phones",)
    assert all(written.get(t.name) == t for t in original.tiers)
    words = original.interval_tier("words")
    assert words is not None
    assert [(w.start, w.end) for w in load_schedule(out / "schedule.json").words] == \
        [(w.start, w.end) for w in words.items]
