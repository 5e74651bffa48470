"""Praat's aligner on real speech in other languages: Asterisk's telephone prompts.

Debian's asterisk-core-sounds-es/-fr/-it (the transcripts, ``core-sounds-LANG.txt.gz``) and
their -wav packages (the recordings: Allison Smith in Mexican Spanish, June Wallack in
Canadian French, Carlo in Italian; 8 kHz, CC BY-SA 3.0), read from ``ROOT/usr/share/...``
(``/`` where installed, or the folder ``dpkg-deb -x`` unpacked them into; more than one
``--root`` may be given). The selection is a rule, the same on every run: every prompt with
a recording whose text has no bracket, digit, ``#``, ``*``, ``/`` or ``?`` inside a word
(an encoding slip) and 5 to 20 words; sorted by name, 10 evenly spaced (``i * n // 10``).

Each is aligned as ``ruth align --language LANG`` does (``align_checked``, aligner "praat")
and judged on what issue 10 asks: every word found, in order, covering the speech. The
speech is where the energy of 10 ms frames is within :data:`SPEECH_DB` of the recording's
loudest frame's; "onset" is the first word's start minus the speech's first
frame, "offset" the last word's end minus its last frame. A word shorter than
:data:`SHORT_S` or longer than :data:`LONG_S` is counted as absurd.

    python benchmarks/align_languages.py --root ROOT [--root ROOT]... [--details]
"""

from __future__ import annotations

import argparse
import re
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from asterisk import listed_prompts  # noqa: E402
from ruth_engine.align import AlignmentError  # noqa: E402
from ruth_engine.align.aligner import align_checked  # noqa: E402
from ruth_engine.align.text import text_markup  # noqa: E402
from ruth_engine.audio import read_audio  # noqa: E402

LANGUAGES = {"es": ("es_MX_f_Allison", "Spanish (Latin America)"),
             "fr": ("fr_CA_f_June", "French (France)"),
             "it": ("it_IT_m_Carlo", "Italian")}
PER_LANGUAGE = 10
SPEECH_DB = 25.0
SHORT_S, LONG_S = 0.04, 2.0


def prompts(roots: list[Path], code: str) -> list[tuple[str, Path, str]]:
    """(name, recording, transcript) of the language's selection (the rule above)."""
    eligible = []
    for name, wav, text in listed_prompts(roots, code, LANGUAGES[code][0]):
        if re.search(r"[\[\](){}<>#*/0-9]|\w\?", text):
            continue
        if 5 <= len(text_markup(text).words) <= 20:
            eligible.append((name, wav, text.strip()))
    eligible.sort()
    n = len(eligible)
    return [eligible[i * n // PER_LANGUAGE] for i in range(min(PER_LANGUAGE, n))]


def speech_span(samples: np.ndarray, rate: int) -> tuple[float, float]:
    """The start of the first and the end of the last 10 ms frame whose energy is within
    SPEECH_DB of the loudest frame's (frames with no window beyond their own 10 ms, so the
    span can start at 0: Asterisk's prompts are cut close to the speech)."""
    frame = rate // 100
    n = len(samples) // frame
    energy = np.sum(samples[:n * frame].astype(np.float64).reshape(n, frame) ** 2, axis=1)
    level = 10 * np.log10(energy + 1e-12)
    loud = np.nonzero(level >= level.max() - SPEECH_DB)[0]
    return float(loud[0] * 0.01), float((loud[-1] + 1) * 0.01)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=Path, action="append", required=True)
    parser.add_argument("--details", action="store_true")
    args = parser.parse_args()
    print("| language | prompts | aligned | words | in order | onset median / worst | "
          "offset median / worst | absurd words | real time (CPU) |\n|---|---|---|---|---|---|---|---|---|")
    for code, (_, language) in LANGUAGES.items():
        chosen = prompts(args.root, code)
        aligned = words = ordered = absurd = 0
        onsets: list[float] = []
        offsets: list[float] = []
        audio_s = cpu = 0.0
        for name, wav, text in chosen:
            samples, rate = read_audio(wav)
            first, last = speech_span(samples, rate)
            began = time.process_time()
            try:
                result = align_checked(samples, rate, text_markup(text), source=name,
                                       aligner="praat", language=language)
            except AlignmentError as exc:
                print(f"  {code} {name}: REFUSED {str(exc)[:300]}")
                continue
            finally:
                cpu += time.process_time() - began
                audio_s += len(samples) / rate
            timed = result.utterance.words
            aligned += 1
            words += len(timed)
            ordered += all(a.end <= b.start + 1e-6 for a, b in zip(timed, timed[1:]))
            lengths = [w.end - w.start for w in timed]
            absurd += sum(not SHORT_S <= d <= LONG_S for d in lengths)
            onsets.append(timed[0].start - first)
            offsets.append(timed[-1].end - last)
            if args.details or not SHORT_S <= min(lengths) or max(lengths) > LONG_S:
                print(f"  {code} {name}: speech {first:.2f}-{last:.2f} s; "
                      + " ".join(f"{w.text}[{w.start:.2f}-{w.end:.2f}]" for w in timed))
        print(f"| {language} | {len(chosen)} | {aligned} | {words} | {ordered} of {aligned} | "
              f"{_ms(onsets)} | {_ms(offsets)} | {absurd} | {audio_s / max(cpu, 1e-9):.1f}x |")


def _ms(errors: list[float]) -> str:
    if not errors:
        return "-"
    worst = max(errors, key=abs)
    return f"{1000 * statistics.median(errors):+.0f} / {1000 * worst:+.0f} ms"


if __name__ == "__main__":
    main()
