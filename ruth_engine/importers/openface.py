"""OpenFace 2 ``FeatureExtraction`` CSV -> measured face tracks (brows, smile, blink, head pose).

A measured track is sampled at the CSV's timestamps (plus the footage's offset into the
schedule's audio); a frame OpenFace did not track (``success`` 0) or tracked with
``confidence`` below the threshold is a gap (NaN in memory, ``null`` in the file), never a 0.
Saved as ``measured.json`` beside a schedule (format ``ruth-measured``, version 1). The
mapping from OpenFace's columns is the one table ``TRACKS``; the head-pose signs are
``POSE_SIGNS`` (OpenFace's rotations are "left-handed positive", in radians, camera axes
x right, y down, z away from the camera).
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

import numpy as np
import numpy.typing as npt

from ruth_engine.export.errors import ImportRefused
from ruth_engine.schedule.model import Action

Array = npt.NDArray[np.float64]

FORMAT, VERSION = "ruth-measured", 1
MEASURED_NAME = "measured.json"
DEFAULT_MIN_CONFIDENCE = 0.75
AU_MAX = 5.0  # OpenFace's AU intensities run 0-5

REQUIRED = ("timestamp", "confidence", "success")
# measured track -> (OpenFace columns averaged, scale); AU intensities 0..5 -> 0..1.
TRACKS: Mapping[str, tuple[tuple[str, ...], float]] = MappingProxyType({
    "brow_raise": (("AU01_r", "AU02_r"), 1.0 / AU_MAX),  # AU 1+2 -> brow_inner, brow_outer
    "frown": (("AU04_r",), 1.0 / AU_MAX),  # AU 4
    "smile": (("AU12_r",), 1.0 / AU_MAX),  # AU 12 (lip corner puller)
    "cheek": (("AU06_r",), 1.0 / AU_MAX),  # AU 6, kept for comparisons; drives nothing
    "blink": (("AU45_r",), 1.0 / AU_MAX),  # AU 45
    "head_pitch": (("pose_Rx",), 180.0 / math.pi),  # degrees, RUTH's signs via POSE_SIGNS
    "head_yaw": (("pose_Ry",), 180.0 / math.pi),
    "head_roll": (("pose_Rz",), 180.0 / math.pi),
    "gaze_yaw": (("gaze_angle_x",), 180.0 / math.pi),
    "gaze_pitch": (("gaze_angle_y",), 180.0 / math.pi),
})
# RUTH: head_pitch > 0 nods down, head_yaw > 0 turns to the model's left, head_roll > 0 tilts
# the top of the head to the model's right; OpenFace's left-handed rotations about x right,
# y down, z into the scene give these signs. Gaze: OpenFace's x > 0 looks to the camera's
# right (the subject's left), y > 0 looks down.
POSE_SIGNS: Mapping[str, float] = MappingProxyType({
    "head_pitch": -1.0, "head_yaw": 1.0, "head_roll": 1.0, "gaze_yaw": 1.0, "gaze_pitch": -1.0,
})
# Which face parameters a measured track drives in ``--animate measured``.
DRIVES: Mapping[str, tuple[str, ...]] = MappingProxyType({
    "brow_raise": ("brow_inner", "brow_outer"), "frown": ("frown",), "smile": ("smile",),
    "blink": ("blink",), "head_pitch": ("head_pitch",), "head_yaw": ("head_yaw",),
    "head_roll": ("head_roll",),
})


@dataclass(frozen=True, eq=False)
class Measured:
    """Measured tracks at ``times`` (seconds in the schedule's audio); NaN is a gap."""

    source: str
    offset: float  # seconds: the footage's time 0 in the schedule's audio
    min_confidence: float
    times: Array  # (n_frames,)
    tracks: Mapping[str, Array]  # name -> (n_frames,), NaN where not measured


def _number(text: str, where: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise ImportRefused(f"{where}: {text.strip()!r} is not a number") from None
    if not math.isfinite(value):
        raise ImportRefused(f"{where}: {text.strip()!r} is not a finite number")
    return value


def parse_openface(text: str, source: str, *, offset: float = 0.0,
                   min_confidence: float = DEFAULT_MIN_CONFIDENCE) -> Measured:
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        raise ImportRefused(f"{source}: empty file; expected OpenFace's CSV header "
                            f"({', '.join(REQUIRED)}, AU01_r, ...)")
    header = [h.strip() for h in rows[0]]
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise ImportRefused(f"{source}:1: not an OpenFace FeatureExtraction CSV: missing "
                            f"column(s) {', '.join(missing)}")
    col = {name: i for i, name in enumerate(header)}
    times: list[float] = []
    valid: list[bool] = []
    values: dict[str, list[float]] = {name: [] for name, (cols, _) in TRACKS.items()
                                      if all(c in col for c in cols)}
    for line, row in enumerate(rows[1:], start=2):
        if not any(cell.strip() for cell in row):
            continue
        if len(row) != len(header):
            raise ImportRefused(f"{source}:{line}: {len(row)} values, but the header names "
                                f"{len(header)} columns")

        def cell(name: str) -> float:
            return _number(row[col[name]], f"{source}:{line}:{col[name] + 1} ({name})")

        t = cell("timestamp") + offset
        if times and t <= times[-1]:
            raise ImportRefused(f"{source}:{line}:{col['timestamp'] + 1} (timestamp): "
                                f"{t - offset:g} does not follow {times[-1] - offset:g}; "
                                "expected increasing times (one face per file: face_id)")
        times.append(t)
        valid.append(cell("success") >= 0.5 and cell("confidence") >= min_confidence)
        for name in values:
            cols, scale = TRACKS[name]
            values[name].append(float(np.mean([cell(c) for c in cols])) * scale
                                * POSE_SIGNS.get(name, 1.0))
    ok = np.array(valid, bool)
    tracks = {}
    for name, vals in values.items():
        arr = np.array(vals, np.float64)
        if name in ("brow_raise", "frown", "smile", "cheek", "blink"):
            arr = np.clip(arr, 0.0, 1.0)
        arr[~ok] = np.nan
        tracks[name] = arr
    return Measured(source, offset, min_confidence, np.array(times, np.float64),
                    MappingProxyType(tracks))


def read_openface(path: str | Path, *, offset: float = 0.0,
                  min_confidence: float = DEFAULT_MIN_CONFIDENCE) -> Measured:
    p = Path(path)
    try:
        text = p.read_text("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ImportRefused(f"{p}: not UTF-8 text ({exc})") from exc
    return parse_openface(text, str(p), offset=offset, min_confidence=min_confidence)


def measured_to_json(m: Measured) -> str:
    def clean(a: Array) -> list[float | None]:
        return [None if math.isnan(v) else round(float(v), 6) for v in a]

    doc = {"format": FORMAT, "version": VERSION, "source": m.source, "offset": m.offset,
           "min_confidence": m.min_confidence, "times": [round(float(t), 6) for t in m.times],
           "tracks": {k: clean(v) for k, v in m.tracks.items()}}
    return json.dumps(doc, indent=0) + "\n"


def load_measured(path: str | Path) -> Measured:
    p = Path(path)
    try:
        doc = json.loads(p.read_text("utf-8"))
    except (OSError, ValueError) as exc:
        raise ImportRefused(f"{p}: cannot read measured tracks: {exc}") from exc
    if not isinstance(doc, dict) or doc.get("format") != FORMAT or doc.get("version") != VERSION:
        raise ImportRefused(f"{p}: not a {FORMAT} version {VERSION} file")
    times = np.array(doc["times"], np.float64)
    tracks = {}
    for k, v in doc["tracks"].items():
        if k not in TRACKS or len(v) != len(times):
            raise ImportRefused(f"{p}: track {k!r} is unknown or not one value per time")
        tracks[k] = np.array([np.nan if x is None else x for x in v], np.float64)
    return Measured(str(doc.get("source", "")), float(doc.get("offset", 0.0)),
                    float(doc.get("min_confidence", DEFAULT_MIN_CONFIDENCE)), times,
                    MappingProxyType(tracks))


def at_times(m: Measured, name: str, t: Array, *, centre: bool = False) -> Array:
    """A track at times ``t``: linear across gaps between measured samples, 0 outside them;
    ``centre`` subtracts the track's median (head pose is relative to the camera)."""
    v = m.tracks[name]
    ok = ~np.isnan(v)
    if not ok.any():
        return np.zeros_like(t)
    vt, vv = m.times[ok], v[ok]
    if centre:
        vv = vv - float(np.median(vv))
    out: Array = np.interp(t, vt, vv, left=0.0, right=0.0)
    return out


# Which measured track shows an action, by (channel, code without "*"); a jog by its main axis.
ACTION_TRACKS: Mapping[tuple[str, str], str] = MappingProxyType({
    ("brow", "1+2"): "brow_raise", ("brow", "4"): "frown", ("smile", "S"): "smile",
    ("blink", "blink"): "blink",
    **{("jog", c): "head_pitch" for c in ("D", "U", "DR", "UR", "DL", "UL")},
    **{("jog", c): "head_yaw" for c in ("R", "L")},
    **{("jog", c): "head_roll" for c in ("J", "C", "TL", "TR")},
})
PEAK_MARGIN = 0.25  # seconds searched either side of an action's own span


def measured_peak(m: Measured, track: str, start: float, end: float) -> float | None:
    """When ``track`` is furthest from rest within [start - margin, end + margin]: its maximum
    for an AU, its largest deviation from the median for head pose; None if not measured there."""
    if track not in m.tracks:
        return None
    v = m.tracks[track]
    sel = (m.times >= start - PEAK_MARGIN) & (m.times <= end + PEAK_MARGIN) & ~np.isnan(v)
    if not sel.any():
        return None
    values = v[sel]
    if track.startswith("head_"):
        values = np.abs(values - float(np.nanmedian(v)))
    return float(m.times[sel][int(np.argmax(values))])


def measured_peaks(m: Measured, actions: Sequence[Action]) -> list[float | None]:
    """For each action (coded or predicted), the measured peak time of its track near it:
    the third column of ``ruth compare`` (None where the face was not measured)."""
    out: list[float | None] = []
    for a in actions:
        track = ACTION_TRACKS.get((a.channel, a.label.removesuffix("*")))
        out.append(None if track is None else measured_peak(m, track, a.start, a.end))
    return out
