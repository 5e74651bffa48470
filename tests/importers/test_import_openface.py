"""OpenFace 2 FeatureExtraction CSV (its real column layout, ", "-separated header) ->
measured tracks: AU intensities scaled to 0..1, head pose in degrees with RUTH's signs,
low-confidence and failed frames as gaps (NaN / null), never zeros; saved beside a
schedule; and the face driven by them (--animate measured)."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ruth_engine.export.errors import ImportRefused
from ruth_engine.importers.openface import (load_measured, measured_to_json, parse_openface)

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "interchange"
AUS = ["01", "02", "04", "05", "06", "07", "09", "10", "12", "14", "15", "17", "20", "23", "25", "26", "45"]


def header() -> list[str]:
    """FeatureExtraction's columns, in its order (OpenFace 2.2, all outputs on)."""
    cols = ["frame", "face_id", "timestamp", "confidence", "success"]
    cols += [f"gaze_{e}_{a}" for e in (0, 1) for a in "xyz"] + ["gaze_angle_x", "gaze_angle_y"]
    cols += [f"eye_lmk_{c}_{i}" for c in ("x", "y", "X", "Y", "Z") for i in range(56)]
    cols += ["pose_Tx", "pose_Ty", "pose_Tz", "pose_Rx", "pose_Ry", "pose_Rz"]
    cols += [f"{c}_{i}" for c in ("x", "y", "X", "Y", "Z") for i in range(68)]
    cols += ["p_scale", "p_rx", "p_ry", "p_rz", "p_tx", "p_ty"] + [f"p_{i}" for i in range(34)]
    cols += [f"AU{a}_r" for a in AUS] + [f"AU{a}_c" for a in AUS[:-1] + ["28", "45"]]
    return cols


def openface_csv(n: int = 90, fps: float = 30.0, sep: str = ", ") -> str:
    """OpenFace 2.0 wrote ", " between columns, 2.2 writes ","; both are read."""
    cols = header()
    lines = [sep.join(cols)]
    for i in range(n):
        t = i / fps
        row = dict.fromkeys(cols, 0.0)
        row.update(frame=i + 1, face_id=0, timestamp=round(t, 3), confidence=0.98, success=1)
        row["AU01_r"] = row["AU02_r"] = 4.0 if 0.5 <= t < 1.0 else 0.2
        row["AU04_r"] = 2.5 if 1.5 <= t < 2.0 else 0.0
        row["AU12_r"] = 5.0 if t >= 2.0 else 0.0
        row["AU45_r"] = 5.0 if 1.2 <= t < 1.3 else 0.0
        row["pose_Rx"] = 0.2 if 1.0 <= t < 1.5 else 0.0  # radians
        if 0.3 <= t < 0.4:
            row["confidence"] = 0.3  # a poor frame
        if i == 60:
            row["success"] = 0
        lines.append(sep.join(f"{row[c]:g}" if isinstance(row[c], float) else str(row[c]) for c in cols))
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("sep", [", ", ","])
def test_real_layout_is_read_and_scaled(sep: str) -> None:
    m = parse_openface(openface_csv(sep=sep), "of.csv")
    assert len(m.times) == 90 and m.times[1] == pytest.approx(1 / 30, abs=1e-3)
    brow = m.tracks["brow_raise"]
    assert brow[int(0.7 * 30)] == pytest.approx(0.8)
    assert brow[int(1.1 * 30)] == pytest.approx(0.04)
    assert m.tracks["frown"][int(1.7 * 30)] == pytest.approx(0.5)
    assert m.tracks["smile"][int(2.5 * 30)] == pytest.approx(1.0)
    assert m.tracks["blink"][int(1.25 * 30)] == pytest.approx(1.0)
    assert abs(m.tracks["head_pitch"][int(1.2 * 30)]) == pytest.approx(math.degrees(0.2))


def test_low_confidence_and_failed_frames_are_gaps_not_zeros() -> None:
    m = parse_openface(openface_csv(), "of.csv")
    gaps = np.isnan(m.tracks["brow_raise"])
    assert set(np.nonzero(gaps)[0]) == {9, 10, 11, 60}
    assert all(np.isnan(v[60]) for v in m.tracks.values())
    doc = json.loads(measured_to_json(m))
    assert doc["tracks"]["brow_raise"][9] is None and doc["tracks"]["brow_raise"][0] == 0.04
    back = load_measured_from(doc)
    assert np.array_equal(np.isnan(back.tracks["frown"]), np.isnan(m.tracks["frown"]))


def load_measured_from(doc: dict[str, object], tmp: Path | None = None) -> object:
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "measured.json"
        p.write_text(json.dumps(doc))
        return load_measured(p)


def test_offset_moves_the_footage_into_the_schedules_time() -> None:
    m = parse_openface(openface_csv(), "of.csv", offset=1.25)
    assert m.times[0] == 1.25


def test_bad_files_are_refused_with_the_place() -> None:
    with pytest.raises(ImportRefused, match=r"of.csv:1: not an OpenFace FeatureExtraction CSV: missing column\(s\) confidence, success"):
        parse_openface("frame, timestamp\n1, 0\n", "of.csv")
    text = openface_csv(3).splitlines()
    text[2] = text[2].replace("0.98", "high", 1)
    with pytest.raises(ImportRefused, match=r"of.csv:3:4 \(confidence\): 'high' is not a number"):
        parse_openface("\n".join(text), "of.csv")
    text = openface_csv(3).splitlines()
    text[3] = text[3].replace("0.98", "inf", 1)
    with pytest.raises(ImportRefused, match=r"of.csv:4:4 \(confidence\): 'inf' is not a finite number"):
        parse_openface("\n".join(text), "of.csv")
    text = openface_csv(3).splitlines()
    text[3] = text[2]  # the same frame twice (or a second face's rows)
    with pytest.raises(ImportRefused, match=r"of.csv:4:3 \(timestamp\): 0.033 does not follow 0.033"):
        parse_openface("\n".join(text), "of.csv")


def test_cli_saves_beside_the_schedule_and_drives_the_face(tmp_path: Path) -> None:
    for name in ("mixed.schedule.json", "speech.wav"):
        (tmp_path / name).write_bytes((FIXTURES / name).read_bytes())
    (tmp_path / "of.csv").write_text(openface_csv())
    run = [sys.executable, "-m", "ruth_engine"]
    done = subprocess.run([*run, "import-openface", str(tmp_path / "of.csv"),
                           str(tmp_path / "mixed.schedule.json")], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "90 frames" in done.stdout and "4 gaps" in done.stdout
    assert (tmp_path / "measured.json").is_file()
    out = tmp_path / "measured.csv"
    done = subprocess.run([*run, "export", "arkit", str(tmp_path / "mixed.schedule.json"), "-o",
                           str(out), "--animate", "measured", "--fps", "30"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    rows = [line.split(",") for line in out.read_text().splitlines()]
    col = {name: i for i, name in enumerate(rows[0])}
    inner = [float(r[col["BrowInnerUp"]]) for r in rows[1:]]
    down = [float(r[col["BrowDownLeft"]]) for r in rows[1:]]
    assert inner[21] == pytest.approx(0.8, abs=0.01)  # 0.7 s: measured AU 1+2, not the rules'
    assert inner[10] == pytest.approx(0.04, abs=0.01)  # a gap is bridged, not a drop to 0
    assert down[51] == pytest.approx(0.5, abs=0.01)  # 1.7 s: the measured frown
    assert down[24] == pytest.approx(0.0, abs=0.01)  # 0.8 s: the rules' frown baton is gone
    jaw = [float(r[col["JawOpen"]]) for r in rows[1:]]
    assert max(jaw) > 0.3  # the lips stay RUTH's


def test_measured_peaks_per_action() -> None:
    from ruth_engine.importers.openface import measured_peaks
    from ruth_engine.schedule.model import Action

    m = parse_openface(openface_csv(), "of.csv")
    actions = [Action("brow", "1+2*", "baton", 0.4, 0.6, 0.6, 0.9, 0.9, 0, 0),
               Action("brow", "4", "underliner", 1.4, 1.6, 1.9, 2.1, 0.9, 0, 1),
               Action("jog", "D*", "baton", 1.0, 1.2, 1.2, 1.4, 1.0, 0, 0),
               Action("blink", "blink", "blink", 1.1, 1.2, 1.25, 1.35, 1.0, 0, 0),
               Action("smile", "S", "underliner", 5.0, 5.1, 5.2, 5.3, 0.7, 0, 0)]
    peaks = measured_peaks(m, actions)
    assert 0.5 <= peaks[0] < 1.0  # AU 1+2 raised from 0.5 s
    assert 1.5 <= peaks[1] < 2.0
    assert 1.0 <= peaks[2] < 1.5  # the measured nod
    assert 1.2 <= peaks[3] < 1.3
    assert peaks[4] is None  # nothing measured there
