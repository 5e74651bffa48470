"""Accents and registers change the pitch that Praat measures in the wave."""

from __future__ import annotations

import numpy as np
import parselmouth
import pytest

from ruth_engine.markup.reader import parse_markup
from ruth_engine.speech.festival import FestivalProcess
from ruth_engine.speech.synthesize import Speech, synthesize

pytestmark = pytest.mark.festival


def _f0(speech: Speech, start: float, end: float) -> np.ndarray:
    sound = parselmouth.Sound(speech.samples.astype(np.float64), speech.sample_rate_hz)
    pitch = sound.to_pitch_ac(time_step=0.005, pitch_floor=60, pitch_ceiling=500)
    times = pitch.xs()
    f0 = pitch.selected_array["frequency"]
    chosen = f0[(times >= start) & (times <= end) & (f0 > 0)]
    assert chosen.size >= 3, f"too little voicing between {start:.3f} and {end:.3f} s"
    return chosen


def _accented_vowel_f0(speech: Speech, word: int) -> float:
    u = speech.utterance
    syllable = u.syllables[u.accented_syllable(word) or 0]
    return float(np.max(_f0(speech, syllable.vowel_start, syllable.vowel_end)))


@pytest.mark.parametrize("voice", ["kal", "ked", "slt"])
def test_high_accent_is_higher_than_low(festival: FestivalProcess, voice: str) -> None:
    text = '((we ()) (saw ()) (the ()) (marmalade ((accent "{}"))) (today ((accent "H*") (tone "L-L%"))))'
    high = synthesize(parse_markup(text.format("H*")), voice, festival)
    low = synthesize(parse_markup(text.format("L*")), voice, festival)
    f_high, f_low = _accented_vowel_f0(high, 3), _accented_vowel_f0(low, 3)
    assert f_high > 1.25 * f_low, (f_high, f_low)


@pytest.mark.parametrize("voice", ["kal", "slt"])
def test_expanded_high_register_is_higher_than_low(festival: FestivalProcess, voice: str) -> None:
    text = ('(({0} ((register "{1}"))) (many ((accent "H*"))) (lemons ((accent "H*") (tone "L-")))'
            ' (grow ((accent "H*"))) (here ((accent "H*") (tone "L-L%"))))')
    high = synthesize(parse_markup(text.format("yes", "H-H")), voice, festival)
    low = synthesize(parse_markup(text.format("yes", "L")), voice, festival)
    span = (high.utterance.words[0].start, high.utterance.words[2].end)
    span_low = (low.utterance.words[0].start, low.utterance.words[2].end)
    peak_high = float(np.max(_f0(high, *span)))
    peak_low = float(np.max(_f0(low, *span_low)))
    assert peak_high > 1.2 * peak_low, (peak_high, peak_low)
    # The second phrase has the default register in both: its pitch barely moves.
    second = [float(np.median(_f0(s, s.utterance.words[3].start, s.utterance.words[4].end)))
              for s in (high, low)]
    assert second[0] == pytest.approx(second[1], rel=0.12)


def test_festival_targets_are_realised_on_kal(festival: FestivalProcess) -> None:
    speech = synthesize(parse_markup('((far ((accent "H*") (tone "L-L%"))))'), "kal", festival)
    peak = max(speech.utterance.targets, key=lambda t: t.f0_hz)
    measured = _f0(speech, peak.time - 0.03, peak.time + 0.03)
    assert float(np.max(measured)) == pytest.approx(peak.f0_hz, rel=0.06)
