"""A recording cut mid-speech: a word of the transcript said before the recording began (or
after it ended) lies in the padding the aligner adds around the recording. It is refused by
name, and ``--force`` aligns it at the recording's edge and marks it (issue 10: MFA's
multilingual_ipa_us_2.flac, whose first word "hey" stopped even ``--force`` with "got no
sound in the alignment")."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from ruth_engine.align.sphinx import EDGE_PHONE_S, SphinxPhone, inside_recording
from ruth_engine.cli import main
from ruth_engine.schedule.io import load_schedule

DATA = Path(__file__).resolve().parent.parent / "fixtures" / "recordings"


def test_phones_in_the_padding_get_the_recordings_edge() -> None:
    # pocketsphinx's times are clamped to 0..duration: the two phones it put before the
    # recording's start both read 0.00-0.00, the third began there and ends at 0.03.
    phones = [SphinxPhone("hh", 0.0, 0.0, 0), SphinxPhone("ey", 0.0, 0.0, 0),
              SphinxPhone("pau", 0.0, 0.0, None), SphinxPhone("k", 0.0, 0.03, 1),
              SphinxPhone("uh", 0.03, 0.40, 1), SphinxPhone("d", 0.40, 0.40, 1)]
    inside = inside_recording(phones, 0.40)
    assert [p.phone for p in inside] == ["hh", "ey", "k", "uh", "d"]  # the empty pause dropped
    assert inside[0].start == 0.0 and inside[-1].end == 0.40
    for a, b in zip(inside, inside[1:]):
        assert a.end == pytest.approx(b.start)
    assert all(p.end - p.start >= EDGE_PHONE_S - 1e-9 for p in inside)
    assert inside[3:] == (SphinxPhone("uh", 0.03, 0.39, 1), SphinxPhone("d", 0.39, 0.40, 1))
    # Phones that need no room are left as they are.
    plain = [SphinxPhone("pau", 0.0, 0.1, None), SphinxPhone("k", 0.1, 0.2, 0)]
    assert inside_recording(plain, 0.2) == tuple(plain)


def _cut(tmp_path: Path, start_s: float, end_s: float | None = None) -> Path:
    import soundfile

    samples, rate = soundfile.read(DATA / "bobby.wav", dtype="float32")
    end = len(samples) if end_s is None else int(end_s * rate)
    path = tmp_path / "cut.wav"
    soundfile.write(path, samples[int(start_s * rate):end], rate)
    return path


@pytest.mark.festival
@pytest.mark.parametrize("start_s, end_s, word, side", [
    # From 0.50 s: "bobby" (0.06-0.41 s in the reference) is gone, "ripped" cut in two.
    (0.50, None, "word 1 'bobby'", "before the recording's start"),
    # Up to 0.70 s: "ledger" (0.74-1.12 s) is gone, "the" cut.
    (0.0, 0.70, "word 4 'ledger'", "after the recording's end"),
])
def test_a_word_said_outside_the_recording_is_refused_by_name_and_forced_at_its_edge(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], start_s: float,
        end_s: float | None, word: str, side: str) -> None:
    wav = _cut(tmp_path, start_s, end_s)
    out = tmp_path / "out"
    args = ["align", str(wav), "--text", "Bobby ripped the ledger.", "-o", str(out)]
    assert main(args) == 2 and not out.exists()
    err = capsys.readouterr().err
    assert re.search(rf"cut\.wav: the transcript does not fit .*{word} at \d\.\d\d-\d\.\d\d s "
                     rf"lies outside the recording: the aligner put \d\.\d\d s of its \d\.\d\d s "
                     rf"in the 0\.2 s of silence it adds {side}", err), err
    assert main(args + ["--force"]) == 0
    err = capsys.readouterr().err
    assert re.search(rf"ruth: warning: .*cut\.wav: {word} does not fit at \d\.\d\d-\d\.\d\d s: "
                     rf"lies outside the recording", err, re.IGNORECASE), err
    schedule = load_schedule(out / "schedule.json")
    assert [w.text for w in schedule.words] == ["Bobby", "ripped", "the", "ledger"]
    index = int(word.split()[1]) - 1
    fit = schedule.words[index].attr("fit")
    assert fit is not None and "outside the recording" in fit
    edge = schedule.words[index]
    assert edge.end > edge.start
    assert (edge.start == 0.0) if index == 0 else (edge.end == pytest.approx(schedule.duration))
