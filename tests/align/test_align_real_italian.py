"""Other languages on real speech: Praat's aligner on a real Italian speaker.

Asterisk's Italian prompts (Debian's asterisk-core-sounds-it-wav and asterisk-core-sounds-it,
installed by ``make setup``; Carlo Flora, CC BY 3.0; 8 kHz telephone speech) with their own
transcripts. ``ruth align --language italian`` must find every word, in order, covering the
speech: the first word starting and the last ending near the speech's edges (from the
recording's energy), no word absurdly short or long. ``dictate/both_help`` is the longest of
the benchmark's selection (20 words, 7.6 s, two sentences: drift would show at its end);
``conf-getpin`` starts with "Prego", whose 'r' eSpeak precedes by a vowel it writes no IPA for
(the word tier once ended "Prego" there, 40 ms long). benchmarks/align_languages.py measures
ten prompts each of Spanish, French and Italian the same way.
"""

from __future__ import annotations

import gzip
from pathlib import Path

import numpy as np
import pytest

from ruth_engine.audio import read_audio
from ruth_engine.cli import main
from ruth_engine.schedule.io import load_schedule

SOUNDS = Path("/usr/share/asterisk/sounds/it_IT_m_Carlo")
TEXTS = Path("/usr/share/doc/asterisk-core-sounds-it/core-sounds-it.txt.gz")
EDGE_S = 0.12  # the first word's start and the last word's end, this close to the speech's
SHORT_S, LONG_S = 0.04, 2.0


def _transcript(name: str) -> str:
    if not (SOUNDS.is_dir() and TEXTS.is_file()):
        pytest.fail("Asterisk's Italian prompts are missing: `make setup` installs "
                    "asterisk-core-sounds-it-wav and asterisk-core-sounds-it")
    for line in gzip.open(TEXTS, "rt", encoding="utf-8-sig").read().splitlines():
        key, colon, text = line.partition(":")
        if colon and key.strip() == name:
            return text.strip()
    raise AssertionError(f"{name} is not in {TEXTS}")


def _speech_span(path: Path) -> tuple[float, float]:
    """The first and last 10 ms frame whose energy is within 25 dB of the loudest frame's."""
    samples, rate = read_audio(path)
    frame = rate // 100
    n = len(samples) // frame
    energy = np.sum(samples[:n * frame].astype(np.float64).reshape(n, frame) ** 2, axis=1)
    loud = np.flatnonzero(10 * np.log10(energy + 1e-12) >= 10 * np.log10(energy.max()) - 25)
    return loud[0] / 100, (loud[-1] + 1) / 100


@pytest.mark.parametrize("name", ["dictate/both_help", "conf-getpin"])
def test_real_italian_prompt_aligns_word_by_word(name: str, tmp_path: Path) -> None:
    text = _transcript(name)
    wav = SOUNDS / f"{name}.wav"
    out = tmp_path / "out"
    assert main(["align", str(wav), "--text", text, "--language", "italian",
                 "-o", str(out)]) == 0
    words = load_schedule(out / "schedule.json").words
    expected = [w.strip(",.;:!?…") for w in text.split()]
    assert [w.text for w in words] == expected
    assert all(a.end <= b.start + 1e-6 for a, b in zip(words, words[1:]))
    first, last = _speech_span(wav)
    assert abs(words[0].start - first) <= EDGE_S, (words[0], first)
    assert abs(words[-1].end - last) <= EDGE_S, (words[-1], last)
    lengths = {w.text: round(w.end - w.start, 3) for w in words}
    assert all(SHORT_S <= w.end - w.start <= LONG_S for w in words), lengths
