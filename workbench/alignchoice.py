"""How recording mode aligns: the recording's language, the aligner, and whether words that
do not fit are aligned all the same (marked) rather than refused (Qt-free).

Saved in the document's settings (``align_language``, ``align_aligner``, ``align_force`` in
the .ruthwb); where the document sets no language, its corpus template's ``language`` (and
``aligner``) holds (docs/templates.md); else English with pocketsphinx, as ``ruth align``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from ruth_engine.align.errors import AlignmentError
from ruth_engine.align.languages import ENGLISH, languages, resolve
from ruth_engine.tiers.template import Template
from workbench.docfile import Setting

LANGUAGE_KEY, ALIGNER_KEY, FORCE_KEY = "align_language", "align_aligner", "align_force"
ALIGNERS = ("sphinx", "praat")


@dataclass(frozen=True)
class AlignChoice:
    language: str | None = None  # an eSpeak language name; None: English
    aligner: str | None = None  # "sphinx" or "praat"; None: sphinx for English, else praat
    force: bool = False  # words that do not fit: aligned and marked, not refused

    def resolved(self) -> tuple[str, str]:
        """(aligner, language) with the defaults filled in, as ``ruth align`` does."""
        language = resolve(self.language) if self.language else ENGLISH
        aligner = self.aligner or ("sphinx" if language.startswith("English") else "praat")
        return aligner, language

    def describe(self) -> str:
        aligner, language = self.resolved()
        return f"{language}, {'pocketsphinx' if aligner == 'sphinx' else 'Praat (eSpeak)'}"


def alignment_choice(settings: Mapping[str, object], template: Template | None = None
                     ) -> AlignChoice:
    """The document's choice; a setting that is not a language or an aligner this
    workbench knows is passed over (the template's, else the default, holds)."""
    language = _language(settings.get(LANGUAGE_KEY))
    aligner = settings.get(ALIGNER_KEY)
    if language is None and template is not None:
        language = _language(template.language)
        if aligner is None:
            aligner = template.aligner
    force = settings.get(FORCE_KEY)
    return AlignChoice(language, aligner if isinstance(aligner, str) and aligner in ALIGNERS
                       else None, force is True)


def _language(value: object) -> str | None:
    if not isinstance(value, str) or not value.strip():
        return None
    try:
        return resolve(value)
    except AlignmentError:
        return None


def set_alignment(settings: dict[str, Setting], choice: AlignChoice) -> None:
    """Write ``choice`` into the document's settings (a default is left out)."""
    for key, value in ((LANGUAGE_KEY, choice.language), (ALIGNER_KEY, choice.aligner)):
        if value is None:
            settings.pop(key, None)
        else:
            settings[key] = value
    if choice.force:
        settings[FORCE_KEY] = True
    else:
        settings.pop(FORCE_KEY, None)


def language_names() -> tuple[str, ...]:
    """The languages to choose from: ``ruth align --languages``' list."""
    return languages()
