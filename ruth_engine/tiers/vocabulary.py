"""Controlled vocabularies of coding-scheme tiers (ELAN's CONTROLLED_VOCABULARY)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Vocabulary:
    id: str  # the CV_ID in ELAN
    description: str
    entries: tuple[tuple[str, str], ...]  # (value, what it means), in coding order

    @property
    def values(self) -> tuple[str, ...]:
        return tuple(value for value, _ in self.entries)
