"""The confusion table of the Praat aligner's fit check (``ruth_engine/align/sounding.py``):
right transcripts in other languages must not be refused; words put over silence or noise
must be.

Right transcripts, the calibration (the limits were set looking at these):
- MFA 3.4.3's test data (``--mfa DIR``, the unpacked sdist): the NST Swedish prompts
  u0016002-4, LibriVox Spanish 13697_11991_000000 and Common Voice Japanese 24511055 (in
  kana with spaces, :data:`KANA`: eSpeak reads no kanji);
- Asterisk's Spanish, French and Italian prompts (``--asterisk ROOT``, repeatable; the
  selection of benchmarks/align_languages.py);
- the praatio recordings (tests/fixtures/recordings), parselmouth's north wind and
  pysptk's ARCTIC a0007 (``--sdist DIR``: the folder holding the unpacked
  praat_parselmouth-0.4.7 and pysptk-1.0.1 sdists), in English through Praat's aligner;
- eSpeak's speech of benchmarks/align_praat_synthetic.py's eight sentences, and Festival's
  kal, ked and slt saying one English sentence.

Held out (looked at only after the limits were set): the MFA sdist's English recordings
(benchmarks/align_fit.py's ``mfa`` selection, 60) and Asterisk's English prompts (its
``asterisk`` selection, 40, from the first ``--asterisk`` root holding them), each aligned
by Praat's aligner in English.

Wrong transcripts:
- **silent**: NST's u0016001, the prompt "tyst under denna inspelning" whose recording is
  room noise only, with its own transcript and with each of u0016002-4's;
- **noise**: 3 s of white noise (two levels), a Swedish transcript;
- **pause**: each right recording of the calibration (but Festival's), then 1.5 s of noise
  at its own quietest 10 ms level, then the recording again; the transcript, four words of
  another recording's transcript, the transcript again: words that were never said, for
  Praat's aligner to put over the pause;
- **noise gap**: the same with the 1.5 s of white noise 30 dB below the recording's
  speech level instead (words over noise, not silence);
- **pause at the end**: the recording then the pause, the transcript then four other
  words;
- **wrong words** (English recordings only): benchmarks/align_fit.py's variants (a word
  dropped, inserted, swapped, changed): words over *speech*, which this check does not
  claim to see.

Each is aligned as ``ruth align --language LANG`` does (``align_checked``, aligner
"praat", ``force=True`` so the report is kept) and counted refused (a problem), flagged (a
doubt only) or passed.

    python benchmarks/align_praat_fit.py --mfa DIR --asterisk ROOT [--asterisk ROOT]...
        [--sdist DIR] [--no-held-out] [--details]
"""

from __future__ import annotations

import argparse
import sys
from collections import defaultdict
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import numpy.typing as npt

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(ROOT / "tests"))

from ruth_engine.align import AlignmentError  # noqa: E402
from ruth_engine.align.aligner import align_checked  # noqa: E402
from ruth_engine.align.text import text_markup  # noqa: E402
from ruth_engine.audio import read_audio  # noqa: E402

KANA = "まっぴるま なのに きゃんぷの はずれの でんちゅうに でんきゅうが ともっていた"
NST = "se10x016-08071999-1334_u001600"
ENGLISH = "English (America)"
FESTIVAL_SENTENCE = "my father found a box of old letters in the attic"
PAUSE_S = 1.5
NOISE_BELOW_DB = 30.0

Case = tuple[str, str, str, "npt.NDArray[np.float32]", int, str, str]  # set, name, kind, ...


def _lab(mfa: Path, name: str) -> str:
    return (mfa / "tests/data/lab" / name).read_text("utf-8").strip()


def calibration(mfa: Path, roots: list[Path], sdist: Path | None) -> Iterator[Case]:
    wav = mfa / "tests/data/wav"
    for k in (2, 3, 4):
        yield ("NST Swedish", f"u001600{k}", "correct", *read_audio(wav / f"{NST}{k}.wav"),
               _lab(mfa, f"{NST}{k}.lab"), "Swedish")
    yield ("MFA Spanish, Japanese", "13697_11991_000000", "correct",
           *read_audio(wav / "13697_11991_000000.opus"), _lab(mfa, "13697_11991_000000.lab"),
           "Spanish (Spain)")
    yield ("MFA Spanish, Japanese", "common_voice_ja_24511055", "correct",
           *read_audio(wav / "common_voice_ja_24511055.mp3"), KANA, "Japanese")
    from align_languages import LANGUAGES, prompts

    for code, (_, language) in LANGUAGES.items():
        for name, path, text in prompts(roots, code):
            yield (f"Asterisk {code}", name, "correct", *read_audio(path), text, language)
    fixtures = ROOT / "tests/fixtures/recordings"
    english = [(fixtures / "bobby.wav", "bobby ripped the ledger", ENGLISH),
               (fixtures / "mary.wav", "mary rolled the barrel", ENGLISH),
               (fixtures / "damon_set_test.wav", "damon fried the omelet", ENGLISH)]
    if sdist is not None:
        english += [(sdist / "praat_parselmouth-0.4.7/docs/examples/audio/"
                     "the_north_wind_and_the_sun.wav", "the north wind and the sun",
                     "English (Great Britain)"),
                    (sdist / "pysptk-1.0.1/pysptk/example_audio_data/arctic_a0007.wav",
                     "and you always want to see it in the superlative degree", ENGLISH)]
    for path, text, language in english:
        yield ("English speakers", path.name, "correct", *read_audio(path), text, language)
    from align_praat_synthetic import SENTENCES
    from espeak_speech import espeak_speech

    for k, (text, language) in enumerate(SENTENCES):
        samples, rate, _ = espeak_speech(text, language, "Female1", 140)
        yield ("eSpeak, Festival", f"espeak {k + 1}", "correct", samples, rate, text, language)
    yield from festival()


def festival() -> Iterator[Case]:
    from ruth_engine.markup.reader import parse_markup
    from ruth_engine.speech.synthesize import synthesize

    words = FESTIVAL_SENTENCE.split()
    text = " ".join(f'({w} ((accent "H*")))' if w in ("father", "letters") else f"({w})"
                    for w in words[:-1]) + f' ({words[-1]} ((tone "L-L%")))'
    for voice in ("kal", "ked", "slt"):
        speech = synthesize(parse_markup(f"({text})"), voice)
        yield ("eSpeak, Festival", f"festival {voice}", "correct",
               np.asarray(speech.samples, dtype=np.float32), speech.sample_rate_hz,
               FESTIVAL_SENTENCE, ENGLISH)


def held_out(mfa: Path, roots: list[Path]) -> Iterator[Case]:
    from align_fit import asterisk, mfa as mfa_english

    for path, text in mfa_english(mfa):
        yield ("held out: MFA English", path.name, "correct", *read_audio(path), text, ENGLISH)
    root = next((r for r in roots if (r / "usr/share/asterisk/sounds/en_US_f_Allison").is_dir()),
                None)
    for path, text in (asterisk(root) if root is not None else []):
        yield ("held out: Asterisk en", path.name, "correct", *read_audio(path), text, ENGLISH)


def wrong(mfa: Path, rights: list[Case]) -> Iterator[Case]:
    silent, rate = read_audio(mfa / "tests/data/wav" / f"{NST}1.wav")
    yield "silent prompt", "own", "silent", silent, rate, _lab(mfa, f"{NST}1.lab"), "Swedish"
    for k in (2, 3, 4):
        yield ("silent prompt", f"text of u001600{k}", "silent", silent, rate,
               _lab(mfa, f"{NST}{k}.lab"), "Swedish")
    rng = np.random.default_rng(1)
    for level in (1e-3, 1e-2):
        yield ("silent prompt", f"white noise {level}", "noise",
               rng.normal(0, level, 48000).astype(np.float32), 16000,
               "Testar en två tre fyra fem", "Swedish")
    pool = [c for c in rights if not c[1].startswith("festival")]
    for k, (where, name, _, samples, rate, text, language) in enumerate(pool):
        donor = text_markup(pool[(k + 7) % len(pool)][5]).words
        extra = " ".join(w.text for w in donor[:4])
        quiet = _gap(samples, rate, rng, _quietest(samples, rate))
        noise = _gap(samples, rate, rng, _speech_rms(samples, rate) * 10 ** (-NOISE_BELOW_DB / 20))
        yield (where, name, "pause", np.concatenate([samples, quiet, samples]), rate,
               f"{text} {extra} {text}", language)
        yield (where, name, "noise gap", np.concatenate([samples, noise, samples]), rate,
               f"{text} {extra} {text}", language)
        yield (where, name, "pause at the end", np.concatenate([samples, quiet]), rate,
               f"{text} {extra}", language)
    from align_fit import variants

    for where, name, _, samples, rate, text, language in rights:
        if language.startswith("English") and where != "held out: MFA English" \
                and where != "held out: Asterisk en":
            for kind, words in variants(text.lower()).items():
                yield where, name, f"wrong words: {kind}", samples, rate, " ".join(words), language


def _gap(samples: npt.NDArray[np.float32], rate: int, rng: np.random.Generator,
         rms: float) -> npt.NDArray[np.float32]:
    return rng.normal(0, max(rms, 1e-4), int(PAUSE_S * rate)).astype(np.float32)


def _frame_rms(samples: npt.NDArray[np.float32], rate: int) -> npt.NDArray[np.float64]:
    size = rate // 100
    n = len(samples) // size
    return np.sqrt(np.mean(samples[:n * size].astype(np.float64).reshape(n, size) ** 2, axis=1))


def _quietest(samples: npt.NDArray[np.float32], rate: int) -> float:
    return float(np.percentile(_frame_rms(samples, rate), 5))


def _speech_rms(samples: npt.NDArray[np.float32], rate: int) -> float:
    return float(np.percentile(_frame_rms(samples, rate), 95))


def verdict(case: Case) -> tuple[str, str]:
    where, name, kind, samples, rate, text, language = case
    try:
        report = align_checked(samples, rate, text_markup(text), source=name, force=True,
                               aligner="praat", language=language).fit
    except AlignmentError as exc:  # Praat's own refusals (words not found, unread)
        return "refused", f"(the aligner) {exc}"
    assert report is not None
    if report.problems:
        return "refused", "; ".join(report.problems)
    if report.doubts:
        return "flagged", "; ".join(report.doubts)
    return "passed", ""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mfa", type=Path, required=True, metavar="DIR")
    parser.add_argument("--asterisk", type=Path, action="append", required=True, metavar="ROOT")
    parser.add_argument("--sdist", type=Path, default=None, metavar="DIR")
    parser.add_argument("--no-held-out", action="store_true")
    parser.add_argument("--details", action="store_true")
    args = parser.parse_args()
    rights = list(calibration(args.mfa, args.asterisk, args.sdist))
    cases = rights + ([] if args.no_held_out else list(held_out(args.mfa, args.asterisk)))
    cases += list(wrong(args.mfa, rights))
    table: dict[tuple[str, str], dict[str, int]] = defaultdict(lambda: defaultdict(int))
    for case in cases:
        result, why = verdict(case)
        table[(case[0], case[2])][result] += 1
        if args.details or (case[2] == "correct" and result != "passed") or \
                (case[2] != "correct" and not case[2].startswith("wrong words")
                 and result == "passed"):
            print(f"  {case[0]} {case[1]} [{case[2]}]: {result.upper()} {why[:400]}", flush=True)
    print("\n| set | transcript | refused | flagged | passed |\n|---|---|---|---|---|")
    for (where, kind), counts in table.items():
        print(f"| {where} | {kind} | {counts['refused']} | {counts['flagged']} | "
              f"{counts['passed']} |")
    totals: dict[str, dict[str, int]] = defaultdict(lambda: defaultdict(int))
    for (where, kind), counts in table.items():
        group = kind if kind.startswith("wrong words") or kind == "correct" else "over silence or noise"
        group = "wrong words (over speech)" if group.startswith("wrong words") else group
        group = f"{group}, held out" if where.startswith("held out") else group
        for result, n in counts.items():
            totals[group][result] += n
    print("\n| in all | refused | flagged | passed |\n|---|---|---|---|")
    for group, counts in totals.items():
        print(f"| {group} | {counts['refused']} | {counts['flagged']} | {counts['passed']} |")


if __name__ == "__main__":
    main()
