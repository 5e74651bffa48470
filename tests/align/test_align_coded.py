"""`ruth align --textgrid`: a coding's own word and phone times are kept (issue 8 item 4),
only what has no times is aligned; phone tiers are never taken as words."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ruth_engine.align.coded import align_coding
from ruth_engine.audio import read_audio
from ruth_engine.cli import main
from ruth_engine.markup.model import Markup, Word
from ruth_engine.schedule.io import load_schedule
from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier, TierSet
from ruth_engine.tiers.textgrid import load_textgrid, save_textgrid

pytestmark = pytest.mark.festival

DATA = Path(__file__).resolve().parent.parent / "fixtures" / "recordings"


def _no_aligner(*args: object, **kwargs: object) -> None:
    raise AssertionError("the aligner ran, but the coding had every time")


def test_words_and_phones_already_timed_are_used_as_they_are() -> None:
    """mary.TextGrid (praatio's, hand-labelled): IPA phones and words, nothing aligned."""
    samples, rate = read_audio(DATA / "mary.wav")
    coding = load_textgrid(DATA / "mary.TextGrid")
    timing = align_coding(samples, rate, coding, aligner=_no_aligner)  # type: ignore[arg-type]
    assert timing.how == "coded" and timing.aligned_words == ()
    words = coding.interval_tier("word")
    assert words is not None
    assert [(w.start, w.end) for w in timing.utterance.words] == \
        [(w.start, w.end) for w in words.items]
    phones = coding.interval_tier("phone")
    assert phones is not None
    spoken = [p for p in timing.utterance.phones if p.phone != "pau"]
    assert [(p.start, p.end) for p in spoken] == [(p.start, p.end) for p in phones.items]
    assert [p.phone for p in spoken][:4] == ["m", "ah", "r", "iy"]  # IPA m ə r i
    assert timing.tiers == coding  # nothing to fill in: the coding comes back as it was


def test_coded_words_are_kept_and_phones_aligned_inside_them(tmp_path: Path,
                                                             capsys: pytest.CaptureFixture[str]) -> None:
    grid = tmp_path / "bobby.TextGrid"
    coding = load_textgrid(DATA / "bobby_words.TextGrid")
    words = coding.interval_tier("word")
    assert words is not None
    # The coder moved a boundary by 23.4 ms and put an H* off the vowel midpoint.
    moved = (Interval(words.items[0].start, words.items[0].end + 0.0234, "Bobby"),
             Interval(words.items[1].start + 0.0234, words.items[1].end, "ripped")) \
        + words.items[2:]
    coding = coding.with_tier(IntervalTier("word", moved)).with_tier(
        PointTier("tones", (Point(0.2011, "H*"), Point(0.7, "X*?"),
                            Point(words.items[-1].end, "L-L%"))))
    save_textgrid(coding, grid)
    out = tmp_path / "out"
    assert main(["align", str(DATA / "bobby.wav"), "--textgrid", str(grid), "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "words: tier 'word', 4 words; the coder's word times kept; phones aligned inside " \
        "them" in printed
    assert "note: 'tones' 'X*?' at 0.7: uncertain whether accented, and of what type: RUTH " \
        "animates H*" in printed
    schedule = load_schedule(out / "schedule.json")
    assert [(w.start, w.end) for w in schedule.words] == [(w.start, w.end) for w in moved]
    for k, word in enumerate(schedule.words):
        inside = [p for p in schedule.phones if p.word == k]
        assert inside and inside[0].start == word.start and inside[-1].end == word.end
    back = load_textgrid(out / "coding.TextGrid")
    assert back.get("word") == coding.get("word") and back.get("tones") == coding.get("tones")
    assert back.get("phrase") == coding.get("phrase")
    assert back.point_tier("tones").items[1].time == 0.7  # type: ignore[union-attr]
    phones = back.interval_tier("phones")  # the aligned phones, added: the coding had none
    assert phones is not None and len(phones.items) >= 12


def test_untimed_words_are_aligned_and_realign_aligns_everything(tmp_path: Path) -> None:
    samples, rate = read_audio(DATA / "bobby.wav")
    untimed = TierSet(0.0, len(samples) / rate, (
        IntervalTier("words", (Interval(0.05, 1.1, "bobby ripped the ledger"),)),))
    timing = align_coding(samples, rate, untimed)
    assert timing.how == "aligned+kept" and timing.aligned_words == (0, 1, 2, 3)
    words = timing.tiers.interval_tier("words")
    assert words is not None and [w.label for w in words.items] == ["bobby", "ripped", "the",
                                                                    "ledger"]
    assert 0.05 <= words.items[0].start < words.items[1].start < words.items[3].end <= 1.1
    timed = load_textgrid(DATA / "bobby_words.TextGrid")
    again = align_coding(samples, rate, timed, realign=True)
    assert again.how == "realigned"
    coded = timed.interval_tier("word")
    assert coded is not None
    assert [(w.start, w.end) for w in again.utterance.words] != \
        [(w.start, w.end) for w in coded.items]
    # the aligner's own times (pocketsphinx's, corrected as align/boundaries.py says)
    from ruth_engine.align.aligner import align_markup

    fresh = align_markup(samples, rate, Markup(tuple(Word(w.label) for w in coded.items)))
    assert [(w.start, w.end) for w in again.utterance.words] == \
        [(w.start, w.end) for w in fresh.words]


def test_a_tier_of_phones_is_refused_as_words(tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    assert main(["align", str(DATA / "bobby.wav"), "--textgrid",
                 str(DATA / "bobby_phones.TextGrid"), "-o", str(out)]) == 2
    assert "'phone' holds phones, not words" in capsys.readouterr().err
    assert main(["align", str(DATA / "bobby.wav"), "--textgrid",
                 str(DATA / "bobby_phones.TextGrid"), "--words-tier", "phone", "-o",
                 str(out)]) == 2
    assert "tier 'phone' holds phones (B AA1 B IY0 R IH1 PT DH ...), not words" in \
        capsys.readouterr().err
    assert not out.exists()


def test_the_words_tier_by_name(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    coding = load_textgrid(DATA / "bobby_words.TextGrid")
    words = coding.interval_tier("word")
    assert words is not None
    renamed = TierSet(coding.xmin, coding.xmax, (IntervalTier("said", words.items),
                                                 IntervalTier("notes", (Interval(0.1, 0.2, "x"),))))
    grid = tmp_path / "c.TextGrid"
    save_textgrid(renamed, grid)
    out = tmp_path / "out"
    assert main(["align", str(DATA / "bobby.wav"), "--textgrid", str(grid), "-o", str(out)]) == 2
    assert main(["align", str(DATA / "bobby.wav"), "--textgrid", str(grid), "--words-tier",
                 "said", "-o", str(out)]) == 0
    assert "words: tier 'said', 4 words" in capsys.readouterr().out
    assert np.allclose([w.start for w in load_schedule(out / "schedule.json").words],
                       [w.start for w in words.items], rtol=0, atol=0)


def test_an_mfa_style_coding_with_silence_marks_and_stress_digits() -> None:
    """Words with "sil"/"sp" intervals between them and ARPAbet phones with stress digits,
    as the Montreal Forced Aligner writes them: used as they are, nothing aligned."""
    samples, rate = read_audio(DATA / "bobby.wav")
    words = load_textgrid(DATA / "bobby_words.TextGrid").interval_tier("word")
    phones = load_textgrid(DATA / "bobby_phones.TextGrid").interval_tier("phone")
    assert words is not None and phones is not None
    marked = IntervalTier("words", (Interval(0.0, words.items[0].start, "sil"),)
                          + words.items + (Interval(words.items[-1].end, len(samples) / rate,
                                                    "sp"),))
    coding = TierSet(0.0, len(samples) / rate, (marked, IntervalTier("phones", phones.items)))
    timing = align_coding(samples, rate, coding, aligner=_no_aligner)  # type: ignore[arg-type]
    assert timing.how == "coded"
    assert [w.text for w in timing.markup.words] == ["BOBBY", "RIPPED", "THE", "LEDGER"]
    assert timing.tiers == coding
    assert [p.phone for p in timing.utterance.phones if p.phone != "pau"][:4] == \
        ["b", "aa", "b", "iy"]
    stressed = [s.stress for s in timing.utterance.syllables if s.word == 0]
    assert stressed == [1, 0]  # BOB-by, from Festival's lexicon


def test_a_coding_longer_than_the_recording_is_refused(tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    coding = TierSet(0.0, 9.0, (IntervalTier("words", (Interval(0.1, 0.5, "bobby"),
                                                       Interval(8.0, 8.5, "ledger"))),))
    grid = tmp_path / "long.TextGrid"
    save_textgrid(coding, grid)
    assert main(["align", str(DATA / "bobby.wav"), "--textgrid", str(grid), "-o",
                 str(tmp_path / "out")]) == 2
    assert "the words run to 8.500 s ('ledger') but the recording is 1.195 s long" in \
        capsys.readouterr().err


def _relabelled_bobby() -> TierSet:
    """bobby_words.TextGrid with every word timed but relabelled "mary rolled the barrel":
    a transcript the aligner's fit check refuses on bobby.wav."""
    coding = load_textgrid(DATA / "bobby_words.TextGrid")
    words = coding.interval_tier("word")
    assert words is not None
    return coding.with_tier(IntervalTier("word", tuple(
        Interval(w.start, w.end, label)
        for w, label in zip(words.items, ["mary", "rolled", "the", "barrel"]))))


def test_a_coding_with_every_word_timed_is_not_refused_by_the_fit_check(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from ruth_engine.align import AlignmentError, align_markup

    samples, rate = read_audio(DATA / "bobby.wav")
    coding = _relabelled_bobby()
    words = coding.interval_tier("word")
    assert words is not None
    with pytest.raises(AlignmentError, match="does not fit the recording"):
        align_markup(samples, rate, Markup(tuple(Word(w.label) for w in words.items)))
    timing = align_coding(samples, rate, coding)  # the aligner places the phones, no check
    assert timing.how == "aligned+kept" and timing.aligned_words == ()
    assert [(w.start, w.end) for w in timing.utterance.words] == \
        [(w.start, w.end) for w in words.items]
    for k, word in enumerate(timing.utterance.words):
        inside = [p for p in timing.utterance.phones if p.word == k]
        assert inside and inside[0].start == word.start and inside[-1].end == word.end

    def refusing(*args: object, **kwargs: object) -> None:
        raise AlignmentError("cannot align")
    spread = align_coding(samples, rate, coding, aligner=refusing)  # type: ignore[arg-type]
    assert spread.how == "spread"
    assert [(w.start, w.end) for w in spread.utterance.words] == \
        [(w.start, w.end) for w in words.items]
    barrel = [p.phone for p in spread.utterance.phones if p.word == 3]
    assert barrel == ["b", "ae", "r", "ax", "l"]  # Festival's lexicon, evenly inside the word
    assert [s.stress for s in spread.utterance.syllables if s.word == 3] == [1, 0]
    grid = tmp_path / "relabelled.TextGrid"
    save_textgrid(coding, grid)
    out = tmp_path / "out"
    assert main(["align", str(DATA / "bobby.wav"), "--textgrid", str(grid), "-o", str(out)]) == 0
    assert "the coder's word times kept; phones aligned inside them" in capsys.readouterr().out
    assert [(w.start, w.end) for w in load_schedule(out / "schedule.json").words] == \
        [(w.start, w.end) for w in words.items]
