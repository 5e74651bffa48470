"""Speech made by Praat's own SpeechSynthesizer (eSpeak), with its word intervals: the
recordings and references of the tests of the Praat aligner (tests/align, tests/workbench)."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt


def espeak_speech(text: str, language: str, voice: str = "Male1", rate_wpm: int = 175
                  ) -> tuple[npt.NDArray[np.float32], int, list[tuple[float, float, str]]]:
    """eSpeak's speech of ``text`` through Praat, and its own word intervals."""
    import parselmouth
    from parselmouth.praat import call

    synth = call("Create SpeechSynthesizer", language, voice)
    call(synth, "Speech output settings", 44100, 0.01, 1.2, 1.0, rate_wpm, "IPA")
    made = call(synth, "To Sound", text, "yes")  # [TextGrid, Sound]
    grid = next(o for o in made if isinstance(o, parselmouth.TextGrid))
    sound = next(o for o in made if isinstance(o, parselmouth.Sound))
    tiers = {str(call(grid, "Get tier name", t)).lower(): t
             for t in range(1, int(call(grid, "Get number of tiers")) + 1)}
    starts = [(a, label) for a, _, label in _intervals(grid, tiers["word"]) if label]
    phones = [(a, b) for a, b, label in _intervals(grid, tiers["phoneme"]) if label]
    # A word ends with the last phone before the next word: Praat's word tier ends a word
    # at the first phone eSpeak writes no IPA for (Italian "Prego": p, '', r, ...).
    words = []
    for k, (start, label) in enumerate(starts):
        until = starts[k + 1][0] if k + 1 < len(starts) else float("inf")
        ends = [b for a, b in phones if start - 1e-6 <= a < until - 1e-6]
        words.append((start, ends[-1] if ends else start, label))
    return sound.values[0].astype(np.float32), int(sound.sampling_frequency), words


def _intervals(grid: object, tier: int) -> list[tuple[float, float, str]]:
    from parselmouth.praat import call

    return [(float(call(grid, "Get start time of interval", tier, i)),
             float(call(grid, "Get end time of interval", tier, i)),
             str(call(grid, "Get label of interval", tier, i)).strip())
            for i in range(1, int(call(grid, "Get number of intervals", tier)) + 1)]
