"""The feedback demo's acknowledgement sounds ("mm-hmm", "uh-huh", "hm?", ...): how they are
made (Festival's kal voice, drawn out by Festival's Duration_Stretch) and what is measured from each sound:
when it starts, peaks in intensity and ends, whether the mouth is closed (a nasal murmur)
or open, and whether it is positive (falling or level pitch: understanding) or negative
(rising: confusion), as the paper logged its recorded samples.

``tools/make_acknowledgements.py`` writes the sounds and their log into
``ruth_engine/data/acknowledgements/``; nothing in the log is typed by hand.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from importlib import resources
from pathlib import Path

import numpy as np
import numpy.typing as npt

INTENSITY_FLOOR_DB = 20.0  # the sound runs while its intensity is within this of its peak
HIGH_BAND_HZ = 1000.0  # a closed mouth (a nasal murmur) has almost nothing above this
CLOSED_HIGH_RATIO = 0.05  # energy above HIGH_BAND_HZ / all energy, below which: closed
RISE_RATIO = 1.12  # last third's F0 over the first third's, above which: a question
LOG_NAME = "acknowledgements.json"


@dataclass(frozen=True)
class Recipe:
    name: str  # the file's stem
    text: str  # what it says, for people
    markup: str  # what Festival is given
    stretch: float  # Festival's Duration_Stretch while it is said


RECIPES = (
    Recipe("mm-hmm", "mm-hmm", '((mm ((accent "H*"))) (hmm ((accent "!H*") (tone "L-L%"))))', 2.2),
    Recipe("uh-huh", "uh-huh", '((uh ((accent "H*"))) (huh ((accent "!H*") (tone "L-L%"))))', 1.5),
    Recipe("mm", "mm", '((mm ((accent "H*") (tone "L-L%"))))', 3.0),
    Recipe("yeah", "yeah", '((yeah ((accent "H*") (tone "L-L%"))))', 1.3),
    Recipe("hm-question", "hm-hm?", '((hmm ((accent "L*"))) (hmm ((tone "H-H%"))))', 1.5),
    Recipe("huh-question", "huh?", '((huh ((accent "L*+H") (tone "H-H%"))))', 2.0),
    Recipe("what-question", "what?", '((what ((accent "L*+H") (tone "H-H%"))))', 1.0),
)


@dataclass(frozen=True)
class Acknowledgement:
    """One sound as logged: the times in seconds from the start of its file."""

    name: str
    text: str
    file: str  # relative to the log
    duration: float
    start: float
    peak: float  # the time of peak intensity
    end: float
    mouth: str  # "closed" or "open"
    polarity: str  # "positive" or "negative"
    high_band_ratio: float  # the measure behind ``mouth``
    f0_rise: float  # the measure behind ``polarity`` (last third over first third)


def measure(samples: npt.NDArray[np.float32], rate: int) -> dict[str, float | str]:
    """Start, peak, end, mouth and polarity, measured from the sound with Praat."""
    import parselmouth

    sound = parselmouth.Sound(samples.astype(np.float64), sampling_frequency=rate)
    intensity = sound.to_intensity(minimum_pitch=75.0, time_step=0.005)
    db = intensity.values[0]  # (n_frames,)
    times = intensity.xs()
    loud = np.flatnonzero(db >= db.max() - INTENSITY_FLOOR_DB)
    start, end = float(times[loud[0]]), float(times[loud[-1]])
    peak = float(times[int(np.argmax(db))])
    ratio = _high_band_ratio(samples, rate, start, end)
    rise = _f0_rise(sound, start, end)
    return {"start": round(start, 3), "peak": round(peak, 3), "end": round(end, 3),
            "mouth": "closed" if ratio < CLOSED_HIGH_RATIO else "open",
            "polarity": "negative" if rise > RISE_RATIO else "positive",
            "high_band_ratio": round(ratio, 4), "f0_rise": round(rise, 3)}


def _high_band_ratio(samples: npt.NDArray[np.float32], rate: int, start: float,
                     end: float) -> float:
    part = samples[int(start * rate):int(end * rate)].astype(np.float64)
    power = np.abs(np.fft.rfft(part * np.hanning(len(part)))) ** 2
    freqs = np.fft.rfftfreq(len(part), 1.0 / rate)
    return float(power[freqs > HIGH_BAND_HZ].sum() / max(power.sum(), 1e-12))


def _f0_rise(sound: object, start: float, end: float) -> float:
    pitch = sound.to_pitch_ac(time_step=0.005, pitch_floor=60.0, pitch_ceiling=400.0)  # type: ignore[attr-defined]
    f0 = pitch.selected_array["frequency"]
    t = pitch.xs()
    voiced = (f0 > 0) & (t >= start) & (t <= end)
    values, when = f0[voiced], t[voiced]
    if len(values) < 6:
        return 1.0
    third = (when[-1] - when[0]) / 3
    first = values[when <= when[0] + third].mean()
    last = values[when >= when[-1] - third].mean()
    return float(last / first) if first > 0 and math.isfinite(last) else 1.0


def log_path() -> Path:
    return Path(str(resources.files("ruth_engine") / "data" / "acknowledgements" / LOG_NAME))


def load_acknowledgements(path: Path | None = None) -> tuple[Acknowledgement, ...]:
    """The shipped sounds' log (or another made by the script)."""
    raw = json.loads((path or log_path()).read_text(encoding="utf-8"))
    return tuple(Acknowledgement(**entry) for entry in raw["sounds"])


def log_json(sounds: list[Acknowledgement], how: str) -> str:
    return json.dumps({"format": "ruth-acknowledgements", "version": 1, "made_by": how,
                       "sounds": [asdict(s) for s in sounds]}, indent=2) + "\n"
