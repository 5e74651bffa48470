"""Make the feedback demo's acknowledgement sounds, reproducibly, and log what is measured
from each (``ruth_engine/apps/acknowledgements.py``):

    python tools/make_acknowledgements.py [OUT_DIR]

Each sound is spoken by Festival's kal diphone voice from RUTH markup, drawn out with
Festival's own ``Duration_Stretch`` (Praat's overlap-add lengthening and PSOLA put random
pulses in unvoiced stretches, so their output differs from run to run; Festival's does not),
trimmed to 0.15 s of silence either side and written as 16 kHz 16-bit WAV; then its start, peak-intensity time, end, mouth
(closed or open) and polarity (positive or negative) are measured from the written sound.
The log refuses a sound whose measured polarity is not what its intonation asked for.
Default OUT_DIR: ruth_engine/data/acknowledgements.
"""

from __future__ import annotations

import io
import sys
from pathlib import Path

import numpy as np
import soundfile

from ruth_engine.apps.acknowledgements import RECIPES, Acknowledgement, LOG_NAME, log_json, measure
from ruth_engine.fileio import atomic_write_bytes, atomic_write_text
from ruth_engine.markup.reader import parse_markup
from ruth_engine.speech.festival import FestivalProcess
from ruth_engine.speech.synthesize import synthesize
from ruth_engine.speech.voices import VOICES

MARGIN_S = 0.15
VOICE = "kal"


def trim(samples: np.ndarray, rate: int) -> np.ndarray:
    loud = np.flatnonzero(np.abs(samples) > 0.01 * np.abs(samples).max())
    first = max(0, loud[0] - int(MARGIN_S * rate))
    last = min(len(samples), loud[-1] + int(MARGIN_S * rate))
    out = samples[first:last].copy()
    return out * (0.7 / np.abs(out).max())


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else Path(__file__).resolve().parents[1] / "ruth_engine" / "data" / "acknowledgements"
    out.mkdir(parents=True, exist_ok=True)
    sounds = []
    with FestivalProcess() as festival:
        festival.start(preload=VOICES[VOICE].selection_call())
        for recipe in RECIPES:
            festival.request(f"(Parameter.set 'Duration_Stretch {recipe.stretch:.3f})")
            speech = synthesize(parse_markup(recipe.markup), VOICE, festival)
            festival.request("(Parameter.set 'Duration_Stretch 1.0)")
            rate = speech.sample_rate_hz
            samples = trim(speech.samples, rate)
            wav = io.BytesIO()
            soundfile.write(wav, samples, rate, format="WAV", subtype="PCM_16")
            atomic_write_bytes(out / f"{recipe.name}.wav", wav.getvalue())
            heard, rate = soundfile.read(out / f"{recipe.name}.wav", dtype="float32")
            m = measure(heard, rate)
            wanted = "negative" if "H-H%" in recipe.markup else "positive"
            if m["polarity"] != wanted:
                raise SystemExit(f"{recipe.name}: measured {m['polarity']} (F0 rise "
                                 f"{m['f0_rise']}), its intonation asks for {wanted}")
            sounds.append(Acknowledgement(recipe.name, recipe.text, f"{recipe.name}.wav",
                                          round(len(heard) / rate, 3), **m))  # type: ignore[arg-type]
            print(f"{recipe.name:13s} start {m['start']:.3f} peak {m['peak']:.3f} end {m['end']:.3f} "
                  f"{m['mouth']:6s} {m['polarity']} (high band {m['high_band_ratio']}, F0 rise {m['f0_rise']})")
    atomic_write_text(out / LOG_NAME, log_json(sounds, "tools/make_acknowledgements.py "
                                               f"(Festival {VOICE}, Duration_Stretch; measured with Praat)"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
