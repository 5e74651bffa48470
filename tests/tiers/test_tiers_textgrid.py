"""Praat TextGrids: our round trip, Praat (parselmouth) reading ours, and ours reading
Praat's in its long and short forms and in UTF-16; malformed files name line and cause."""

from __future__ import annotations

from pathlib import Path

import parselmouth
import pytest
from hypothesis import HealthCheck, given, settings
from parselmouth.praat import call
from tiers_strategies import tiersets

from ruth_engine.tiers.errors import TierError, TierFormatError
from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier, TierSet
from ruth_engine.tiers.textgrid import load_textgrid, parse_textgrid, save_textgrid, textgrid_text

SAMPLE = TierSet(0.0, 2.5, (
    IntervalTier("words", (Interval(0.2, 0.7, "far"), Interval(0.7, 1.3, "greater"),
                           Interval(1.6, 2.1, "café \"noir\""))),
    PointTier("tones", (Point(0.4, "L+H*"), Point(1.3, "H-"), Point(2.1, "L-L%"))),
    PointTier("empty"),
    IntervalTier("none"),
))


@settings(max_examples=150, deadline=None)  # timing varies on a loaded machine
@given(tiersets(min_tiers=1))
def test_round_trip_through_text(tierset: TierSet) -> None:
    assert parse_textgrid(textgrid_text(tierset)) == tierset


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(tiersets(min_tiers=1))
def test_praat_reads_what_we_write_and_we_read_what_praat_writes(tmp_path: Path,
                                                                 tierset: TierSet) -> None:
    ours, theirs = tmp_path / "ours.TextGrid", tmp_path / "praat.TextGrid"
    save_textgrid(tierset, ours)
    grid = parselmouth.read(str(ours))
    assert call(grid, "Get number of tiers") == len(tierset.tiers)
    for n, tier in enumerate(tierset.tiers, 1):
        assert call(grid, "Get tier name", n) == tier.name
        if isinstance(tier, PointTier):
            assert [call(grid, "Get label of point", n, i)
                    for i in range(1, len(tier.items) + 1)] == [p.label for p in tier.items]
    call(grid, "Save as text file", str(theirs))
    assert load_textgrid(theirs) == tierset


def test_praat_sees_our_tiers_labels_and_times(tmp_path: Path) -> None:
    path = tmp_path / "sample.TextGrid"
    save_textgrid(SAMPLE, path)
    grid = parselmouth.read(str(path))
    assert call(grid, "Is interval tier", 1) == 1 and call(grid, "Is interval tier", 2) == 0
    # Gaps are written as empty intervals: 0-0.2, far, greater, 1.3-1.6, café, 2.1-2.5
    assert call(grid, "Get number of intervals", 1) == 6
    assert call(grid, "Get label of interval", 1, 5) == 'café "noir"'
    assert call(grid, "Get start time of interval", 1, 5) == 1.6
    assert call(grid, "Get time of point", 2, 3) == 2.1
    assert call(grid, "Get number of intervals", 4) == 1


@pytest.mark.parametrize("command", ["Save as text file", "Save as short text file"])
def test_we_read_textgrids_praat_makes(tmp_path: Path, command: str) -> None:
    sound = parselmouth.Sound([0.0] * 16000, sampling_frequency=16000)
    grid = call(sound, "To TextGrid", "words tones", "tones")
    call(grid, "Insert boundary", 1, 0.25)
    call(grid, "Insert boundary", 1, 0.5)
    call(grid, "Set interval text", 1, 2, "ñandú")  # non-ASCII: Praat writes UTF-16
    call(grid, "Insert point", 2, 0.4, "H*")
    path = tmp_path / "praat.TextGrid"
    call(grid, command, str(path))
    assert path.read_bytes()[:2] in (b"\xfe\xff", b"\xff\xfe")
    assert load_textgrid(path) == TierSet(0.0, 1.0, (
        IntervalTier("words", (Interval(0.25, 0.5, "ñandú"),)),
        PointTier("tones", (Point(0.4, "H*"),))))


def test_utf16_without_byte_order_mark_and_utf8_with_one(tmp_path: Path) -> None:
    text = textgrid_text(SAMPLE)
    for data in (text.encode("utf-16-le"), text.encode("utf-16-be"), text.encode("utf-8-sig")):
        path = tmp_path / "x.TextGrid"
        path.write_bytes(data)
        assert load_textgrid(path) == SAMPLE


GOOD_START = 'File type = "ooTextFile"\nObject class = "TextGrid"\n\nxmin = 0\nxmax = 1\n'


@pytest.mark.parametrize("text, message", [
    ('File type = "ooBinaryFile"\n', ':1: expected File type = "ooTextFile", found '
     "'ooBinaryFile' (Praat's binary files cannot be read; save as a text file)"),
    ('File type = "ooTextFile"\nObject class = "Sound"\n',
     ":2: expected Object class = \"TextGrid\", found 'Sound'"),
    (GOOD_START + "tiers? <exists>\nsize = 1\nitem []:\n  item [1]:\n    class = \"IntervalTier\"\n"
     '    name = "words"\n    xmin = 0\n    xmax = 1\n    intervals: size = 2\n'
     '    intervals [1]:\n      xmin = 0\n      xmax = 0.5\n      text = "a"\n',
     ":18: the file ends where the xmin of interval 2 of tier 'words' was expected"),
    (GOOD_START + 'tiers? <exists>\nsize = 1\nitem []:\n  item [1]:\n    class = "Foo"\n'
     '    name = "x"\n    xmin = 0\n    xmax = 1\n    points: size = 0\n',
     ":10: tier 1 has class 'Foo'; expected \"IntervalTier\" or \"TextTier\""),
    (GOOD_START + 'tiers? <exists>\nsize = 1\nitem []:\n  item [1]:\n    class = "TextTier"\n'
     '    name = "t"\n    xmin = 0\n    xmax = 1\n    points: size = 1\n    points [1]:\n'
     '      number = "H*"\n',
     ":16: expected the time of point 1 of tier 't' (a number), found 'H*'"),
    (GOOD_START + 'tiers? <exists>\nsize = 1\nitem []:\n  item [1]:\n    class = "TextTier"\n'
     '    name = "t\n', ':11: a string is never closed'),
    (GOOD_START + 'tiers? <exists>\nsize = 1\nitem []:\n  item [1]:\n    class = "TextTier"\n'
     '    name = "t"\n    xmin = 0\n    xmax = 1\n    points: size = 2\n    points [1]:\n'
     '      number = 0.5\n      mark = "a"\n    points [2]:\n      number = 0.2\n'
     '      mark = "b"\n',
     ":10: point tier 't': point 2 @0.2 'b' is not after point 1 @0.5 'a'"),
    (GOOD_START.replace("xmax = 1", "xmax = 0"), "bad.TextGrid: a tier set spans xmin..xmax"),
])
def test_malformed_textgrids_name_file_line_and_expectation(tmp_path: Path, text: str,
                                                            message: str) -> None:
    path = tmp_path / "bad.TextGrid"
    path.write_text(text if "tiers?" in text or "xmax = 0" not in text
                    else text + "tiers? <absent>\n", "utf-8")
    with pytest.raises(TierFormatError) as caught:
        load_textgrid(path)
    assert str(caught.value).startswith(str(path))
    assert message in str(caught.value)


def test_no_tiers_is_refused_on_writing_but_read() -> None:
    with pytest.raises(TierError, match="a Praat TextGrid needs at least one tier"):
        textgrid_text(TierSet(0.0, 1.0))
    assert parse_textgrid(GOOD_START + "tiers? <absent>\n") == TierSet(0.0, 1.0)


def test_unreadable_and_undecodable_files(tmp_path: Path) -> None:
    with pytest.raises(TierFormatError, match="cannot read the TextGrid"):
        load_textgrid(tmp_path / "missing.TextGrid")
    path = tmp_path / "latin1.TextGrid"
    path.write_bytes(GOOD_START.encode() + b"\xe9\n")
    with pytest.raises(TierFormatError, match=r"latin1.TextGrid:6: not UTF-8 or UTF-16 text"):
        load_textgrid(path)
