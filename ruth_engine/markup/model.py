"""Value types for a marked-up utterance: words with attribute-value pairs.

Positions (line, column, 1-based) are kept for error messages but take no part in
equality, so markup read back from its written form compares equal.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Attribute:
    """``(name "value")``, or ``(name)`` alone, a bare tag, where ``value`` is None."""

    name: str
    value: str | None
    line: int = field(default=0, compare=False)
    column: int = field(default=0, compare=False)

    @property
    def is_bare(self) -> bool:
        return self.value is None


@dataclass(frozen=True)
class Word:
    text: str
    attributes: tuple[Attribute, ...] = ()
    line: int = field(default=0, compare=False)
    column: int = field(default=0, compare=False)

    def get(self, name: str) -> Attribute | None:
        """The word's attribute called ``name``, or None."""
        for attribute in self.attributes:
            if attribute.name == name:
                return attribute
        return None

    def value(self, name: str) -> str | None:
        """The value of attribute ``name``; None if absent or bare."""
        attribute = self.get(name)
        return None if attribute is None else attribute.value

    def has(self, name: str) -> bool:
        return self.get(name) is not None


@dataclass(frozen=True)
class Markup:
    """One utterance: a sequence of marked-up words."""

    words: tuple[Word, ...]
    source: str = field(default="<string>", compare=False)  # file the markup came from
