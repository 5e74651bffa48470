"""Warnings for attribute names one edit away from a known one (``acent`` -> ``accent``).

An unknown attribute is carried through untouched (docs/markup.md), so a misspelled
``accent`` would silently be no accent at all; ``ruth check`` warns about it instead.
"""

from __future__ import annotations

from ruth_engine.errors import Problem
from ruth_engine.markup.model import Markup
from ruth_engine.vocab import KNOWN_ATTRIBUTES

# ``pos`` is read by the speech layer (a part-of-speech tag for Festival).
NAMES: tuple[str, ...] = KNOWN_ATTRIBUTES + ("pos",)


def one_edit_apart(a: str, b: str) -> bool:
    """One insertion, deletion, substitution or swap of neighbours turns ``a`` into ``b``."""
    if a == b or abs(len(a) - len(b)) > 1:
        return False
    if len(a) == len(b):
        diff = [i for i in range(len(a)) if a[i] != b[i]]
        return len(diff) == 1 or (len(diff) == 2 and diff[1] == diff[0] + 1
                                  and a[diff[0]] == b[diff[1]] and a[diff[1]] == b[diff[0]])
    short, long = (a, b) if len(a) < len(b) else (b, a)
    return any(long[:i] + long[i + 1:] == short for i in range(len(long)))


def misspelled_attributes(markup: Markup) -> list[Problem]:
    """A problem for every unknown attribute name one edit away from a known one."""
    found = []
    for word in markup.words:
        for attribute in word.attributes:
            if attribute.name in NAMES:
                continue
            near = [name for name in NAMES if one_edit_apart(attribute.name, name)]
            if near:
                found.append(Problem(markup.source, attribute.line, attribute.column,
                                     attribute.name, f"unknown attribute {attribute.name!r} "
                                     f"(carried through, not acted on): did you mean "
                                     f"{' or '.join(repr(n) for n in near)}?"))
    return found
