"""The measured column of ``ruth compare`` and ``ruth batch --compare``: for each coded action,
when its measured track (``ruth import-openface``'s measured.json) peaks near it, and that
time minus the coded time; from a CSV in OpenFace 2.2's real column layout
(tests/fixtures/interchange/bobby.openface.csv, its values described in
make_bobby_openface.py)."""

from __future__ import annotations

import csv
import shutil
from pathlib import Path
from types import MappingProxyType

import numpy as np
import pytest
from test_compare import DATA, _coding

from ruth_engine.cli import main
from ruth_engine.compare import COLUMNS, MEASURED_COLUMNS, comparison_csv, rows_of, with_measured
from ruth_engine.importers.openface import Measured
from ruth_engine.schedule.model import CodedAction, Schedule, Word

CSV = Path(__file__).resolve().parents[1] / "fixtures" / "interchange" / "bobby.openface.csv"
OFFSET = 0.1  # the footage starts 0.1 s into bobby.wav
# where the fixture's tracks peak, in the audio's time (footage time + OFFSET)
BROW_PEAK, PITCH_PEAK, BLINK_PEAK = 0.30 + OFFSET, 26 / 30 + OFFSET, 28 / 30 + OFFSET


def _read(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


def test_measured_peak_skips_gaps_and_is_set_against_the_coded_time() -> None:
    times = np.arange(0.0, 1.0, 0.1)
    brow = np.array([0, 0.1, 0.2, 0.9, 0.4, 0.1, 0, 0, 0, 0], np.float64)
    brow[3] = np.nan  # the highest frame was not trusted: a gap, not the peak
    blink = np.zeros(10)
    blink[7] = 1.0
    measured = Measured("m", 0.0, 0.75, times, MappingProxyType({"brow_raise": brow,
                                                                  "blink": blink}))
    coded = (CodedAction("brow", "1+2", "underliner", "brow", 0.1, None, 0.5),
             CodedAction("blink", "blink", "blink", "blinks", None, 0.65, None),
             CodedAction("smile", "S", "underliner", "smile", 0.0, None, 0.9))
    schedule = Schedule("a.wav", 1.0, (Word("a", 0.0, 1.0, ()),), (), (), (), (), (), (),
                        coded=coded)
    rows = with_measured(rows_of("x", schedule), measured)
    brow_row, blink_row, smile_row = (r.values() for r in rows)
    assert float(brow_row["measured_peak"]) == pytest.approx(0.4)
    assert float(brow_row["measured_delta_ms"]) == pytest.approx(100.0)  # 0.4 - middle 0.3
    assert float(blink_row["measured_peak"]) == pytest.approx(0.7)
    assert float(blink_row["measured_delta_ms"]) == pytest.approx(50.0)  # 0.7 - peak 0.65
    assert smile_row["measured_track"] == "smile" and smile_row["measured_peak"] == ""
    header = comparison_csv(rows, measured=True).splitlines()[0].split(",")
    assert header == [*COLUMNS, *MEASURED_COLUMNS]
    assert comparison_csv(rows).splitlines()[0].split(",") == list(COLUMNS)


@pytest.mark.festival
def test_compare_with_measured_tracks_from_openface(tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    coding = tmp_path / "bobby.TextGrid"
    _coding(coding)
    first = tmp_path / "first"
    assert main(["compare", str(DATA / "bobby.wav"), str(coding), "-o", str(first)]) == 0
    assert "measured_peak" not in (first / "comparison.csv").read_text()
    assert main(["import-openface", str(CSV), str(first / "schedule.json"),
                 "--offset", str(OFFSET)]) == 0
    out = tmp_path / "out"
    capsys.readouterr()
    assert main(["compare", str(DATA / "bobby.wav"), str(coding), "-o", str(out),
                 "--measured", str(first / "measured.json")]) == 0
    printed = capsys.readouterr().out
    assert "brow: 1 coded, 1 predicted; onset " in printed and "measured - coded " in printed
    rows = {r["channel"]: r for r in _read(out / "comparison.csv")}
    brow, jog, blink = rows["brow"], rows["jog"], rows["blink"]
    assert (brow["measured_track"], jog["measured_track"], blink["measured_track"]) == (
        "brow_raise", "head_pitch", "blink")
    assert float(brow["measured_peak"]) == pytest.approx(BROW_PEAK, abs=1e-6)
    assert float(brow["measured_delta_ms"]) == pytest.approx((BROW_PEAK - 0.375) * 1000, abs=1e-3)
    assert float(jog["measured_peak"]) == pytest.approx(PITCH_PEAK, abs=1e-3)
    assert float(jog["measured_delta_ms"]) == pytest.approx((PITCH_PEAK - 0.95) * 1000, abs=1)
    assert float(blink["measured_peak"]) == pytest.approx(BLINK_PEAK, abs=1e-3)
    assert float(blink["measured_delta_ms"]) == pytest.approx((BLINK_PEAK - 1.0) * 1000, abs=1)
    summary = {r["channel"]: r for r in _read(out / "comparison-summary.csv")}
    assert summary["brow"]["measured_n"] == "1"
    assert summary["brow"]["measured_median_ms"] == f"{float(brow['measured_delta_ms']):.1f}"


@pytest.mark.festival
def test_batch_compare_finds_an_items_measured_json(tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    corpus = tmp_path / "corpus"
    (corpus / "s2").mkdir(parents=True)
    shutil.copy(DATA / "bobby.wav", corpus / "bobby.wav")
    _coding(corpus / "bobby.TextGrid")
    shutil.copy(DATA / "bobby.wav", corpus / "s2" / "take2.wav")
    _coding(corpus / "s2" / "take2.TextGrid")
    scratch = tmp_path / "scratch"
    assert main(["compare", str(DATA / "bobby.wav"), str(corpus / "bobby.TextGrid"), "-o",
                 str(scratch)]) == 0
    # beside the recording in the corpus: bobby.measured.json; take2 has none
    assert main(["import-openface", str(CSV), str(scratch / "schedule.json"), "--offset",
                 str(OFFSET), "-o", str(corpus / "bobby.measured.json")]) == 0
    out = tmp_path / "out"
    capsys.readouterr()
    assert main(["batch", str(corpus), "-o", str(out), "--jobs", "1", "--compare"]) == 0
    printed = capsys.readouterr().out
    assert f"measured: bobby: {corpus / 'bobby.measured.json'}" in printed
    rows = _read(out / "comparison.csv")
    bobby = [r for r in rows if r["item"] == "bobby"]
    take2 = [r for r in rows if r["item"] == "s2/take2"]
    assert len(bobby) == len(take2) == 3
    assert all(r["measured_peak"] for r in bobby) and not any(r["measured_peak"] for r in take2)
    brow = next(r for r in bobby if r["channel"] == "brow")
    assert float(brow["measured_peak"]) == pytest.approx(BROW_PEAK, abs=1e-6)
    # beside the item's schedule in OUT wins: it is where import-openface writes by default
    shutil.copy(corpus / "bobby.measured.json", out / "s2" / "take2" / "measured.json")
    (corpus / "bobby.measured.json").unlink()
    from ruth_engine.batch import Outcome, write_comparison
    lines = write_comparison(out, [Outcome("bobby", "done", ""), Outcome("s2/take2", "done", "")],
                             corpus)
    assert lines[0] == f"measured: s2/take2: {out / 's2' / 'take2' / 'measured.json'}"
    rows = _read(out / "comparison.csv")
    assert [bool(r["measured_peak"]) for r in rows] == [False] * 3 + [True] * 3
