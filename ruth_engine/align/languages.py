"""The languages Praat's eSpeak-based aligner speaks, and where their words are stressed.

eSpeak marks no stress in the phones Praat's aligner returns, so a word's stressed
syllable comes from the language's usual rule (first, penultimate or final syllable):
right for languages with fixed stress (Czech, Finnish, Hungarian, Polish, French at the
phrase level), a guess where stress is lexical (Spanish, Italian, Russian, Greek, ...).
"""

from __future__ import annotations

from functools import cache
from importlib import resources

from ruth_engine.align.errors import AlignmentError

ENGLISH = "English (America)"

# Languages whose words are usually stressed on the last syllable but one, or on the last;
# every other language: on the first.
PENULTIMATE = frozenset({
    "Aragonese", "Catalan", "Esperanto", "Indonesian", "Interlingua", "Italian", "Latin",
    "Lingua Franca Nova", "Malay", "Papiamento", "Polish", "Portuguese (Brazil)",
    "Portuguese (Portugal)", "Romanian", "Setswana", "Spanish (Latin America)",
    "Spanish (Spain)", "Swahili", "Welsh", "Greek", "Greek (Ancient)", "Russian",
    "Bulgarian", "Macedonian", "Lojban"})
FINAL = frozenset({
    "Armenian (East Armenia)", "Armenian (West Armenia)", "Azerbaijani", "French (Belgium)",
    "French (France)", "French (Switzerland)", "Kyrgyz", "Persian", "Persian (Pinglish)",
    "Tatar", "Turkish", "Kurdish"})


@cache
def languages() -> tuple[str, ...]:
    """Every language name ``Create SpeechSynthesizer`` takes, sorted."""
    text = resources.files("ruth_engine").joinpath("data/espeak_languages.txt").read_text("utf-8")
    return tuple(line.strip() for line in text.splitlines()
                 if line.strip() and not line.startswith("#"))


def resolve(name: str) -> str:
    """The language called ``name`` (any case; a unique prefix such as "German" or
    "Spanish (Spain)"; "Spanish" alone is ambiguous and refused with the choices;
    "English" is English (America), pocketsphinx's)."""
    wanted = name.strip().casefold()
    if wanted in ("english", "en"):
        return ENGLISH
    exact = [lang for lang in languages() if lang.casefold() == wanted]
    if exact:
        return exact[0]
    starts = [lang for lang in languages() if lang.casefold().startswith(wanted)]
    if len(starts) == 1:
        return starts[0]
    if starts:
        raise AlignmentError(f"language {name!r} is ambiguous: one of {', '.join(starts)}")
    raise AlignmentError(f"language {name!r} is not one eSpeak speaks "
                         f"(`ruth align --languages` lists the {len(languages())} it does)")


def stressed_syllable(language: str, syllables: int) -> int:
    """Index of the stressed syllable of a word of ``syllables`` syllables."""
    if syllables <= 1:
        return 0
    if language in FINAL:
        return syllables - 1
    if language in PENULTIMATE:
        return syllables - 2
    return 0
