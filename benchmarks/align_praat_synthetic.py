"""Praat's aligner against known word times: eSpeak's speech (its Female1 voice, 140 words
a minute, through Praat: tests/espeak_speech.py, the synthesiser's own word tier as the
reference) of eight sentences in five languages, three of them of two sentences or with
commas (Asterisk's prompts' texts), aligned as ``ruth align --language`` does (Male1 at
its own rate). Prints each sentence's median and worst word-boundary error and the pooled
median, 90th percentile, share within 50 ms and worst.

Synthetic speech that pauses where the aligner's synthesis pauses: an upper bound on what
real speakers get, and a check of the word mapping, not of the phones.

    python benchmarks/align_praat_synthetic.py
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from espeak_speech import espeak_speech  # noqa: E402
from ruth_engine.align.aligner import align_checked  # noqa: E402
from ruth_engine.align.text import text_markup  # noqa: E402

SENTENCES = [
    ("Der Nordwind und die Sonne stritten sich, wer von ihnen der Stärkere wäre.", "German"),
    ("El viento del norte y el sol discutían sobre cuál de ellos era el más fuerte.",
     "Spanish (Spain)"),
    ("Prego premere il numero della conferenza.", "Italian"),
    ("Votre mot de passe a été changé. Veuillez essayer de nouveau.", "French (France)"),
    ("Clave incorrecta. Por favor, ingrese su numero de agente seguido por la tecla de numero.",
     "Spanish (Latin America)"),
    ("Password errata. Prego digitare la password seguita dal tasto cancelletto.", "Italian"),
    ("Désolé, il n'y a pas d'appels en attente à ce poste. Veuillez essayer de nouveau.",
     "French (France)"),
    ("Ese agente ya ha sido autenticado. Por favor ingrese su numero de agente.",
     "Spanish (Latin America)"),
]


def main() -> None:
    pooled: list[float] = []
    for text, language in SENTENCES:
        samples, rate, reference = espeak_speech(text, language, "Female1", 140)
        words = align_checked(samples, rate, text_markup(text), aligner="praat",
                              language=language).utterance.words
        errors = [abs(a - b) for w, (start, end, _) in zip(words, reference)
                  for a, b in ((w.start, start), (w.end, end))]
        pooled += errors
        print(f"{language:24s} {text[:32]:32s} median {1000 * np.median(errors):4.0f} ms, "
              f"worst {1000 * max(errors):4.0f} ms")
    ms = np.array(pooled) * 1000
    print(f"pooled: {len(ms)} boundaries, median {np.median(ms):.1f} ms, 90th percentile "
          f"{np.percentile(ms, 90):.0f} ms, within 50 ms {100 * np.mean(ms <= 50):.0f}%, "
          f"worst {ms.max():.0f} ms")


if __name__ == "__main__":
    main()
