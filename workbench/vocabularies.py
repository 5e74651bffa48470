"""A document's own choice of controlled vocabulary per tier (Tier ▸ Set vocabulary…), laid
over its corpus template and saved in the document's settings (Qt-free).

A setting ``vocabulary:TIER`` is one of ``none`` (free labels), ``cv:ID`` (a vocabulary
the template defines, by its ELAN CV_ID) or ``values:A|B|C`` (the coder's own list, in
coding order). The template file itself is never changed.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace

from ruth_engine.tiers.model import IntervalTier, TierSet
from ruth_engine.tiers.template import Template, TierSpec
from ruth_engine.tiers.vocabulary import Vocabulary

PREFIX = "vocabulary:"
NONE, CV, VALUES = "none", "cv:", "values:"
SEPARATOR = "|"


def known(template: Template) -> dict[str, Vocabulary]:
    """The vocabularies a template defines, by id (several tiers may share one)."""
    return {v.id: v for v in template.vocabularies().values()}


def custom(tier: str, values: list[str]) -> Vocabulary:
    """The coder's own vocabulary for ``tier``: the values in order, without blanks or
    repeats."""
    seen: list[str] = []
    for value in (v.strip() for v in values):
        if value and value not in seen and SEPARATOR not in value:
            seen.append(value)
    return Vocabulary(f"{tier}-own", f"the coder's own labels for {tier}",
                      tuple((v, "") for v in seen))


def setting_of(vocabulary: Vocabulary | None, template: Template) -> str:
    if vocabulary is None:
        return NONE
    if known(template).get(vocabulary.id) == vocabulary:
        return CV + vocabulary.id
    return VALUES + SEPARATOR.join(vocabulary.values)


def vocabulary_of(setting: str, tier: str, template: Template) -> Vocabulary | None:
    """The vocabulary a setting names (unknown or bad settings: the template's own)."""
    if setting == NONE:
        return None
    if setting.startswith(CV) and setting[len(CV):] in known(template):
        return known(template)[setting[len(CV):]]
    if setting.startswith(VALUES):
        return custom(tier, setting[len(VALUES):].split(SEPARATOR))
    return template.vocabularies().get(tier)


def with_vocabulary(template: Template, tiers: TierSet | None, tier: str,
                    vocabulary: Vocabulary | None) -> Template:
    """The template with ``tier``'s vocabulary replaced (a tier the template does not name
    gets a spec of its own, of the kind it has in ``tiers``)."""
    specs = list(template.tiers)
    for k, spec in enumerate(specs):
        if spec.name == tier:
            specs[k] = replace(spec, vocabulary=vocabulary)
            return replace(template, tiers=tuple(specs))
    found = tiers.get(tier) if tiers is not None else None
    kind = "interval" if found is None or isinstance(found, IntervalTier) else "point"
    specs.append(TierSpec(tier, kind, "the coder's own tier", vocabulary))
    return replace(template, tiers=tuple(specs))


def applied(template: Template, tiers: TierSet | None,
            settings: Mapping[str, object]) -> Template:
    """The template with every ``vocabulary:TIER`` setting of a document laid over it."""
    base = template  # settings name the vocabularies of the template as the file has it
    for key, value in sorted(settings.items()):
        if key.startswith(PREFIX) and isinstance(value, str):
            tier = key[len(PREFIX):]
            template = with_vocabulary(template, tiers, tier, vocabulary_of(value, tier, base))
    return template
