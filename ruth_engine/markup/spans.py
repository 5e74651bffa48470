"""Where a markup's underliners run: from the word that opens one to the bare tag that
closes it (both included), per channel. One reading, shared by the schedule and the tiers."""

from __future__ import annotations

from dataclasses import dataclass

from ruth_engine.markup.model import Markup
from ruth_engine.vocab import Channel, is_baton


@dataclass(frozen=True)
class UnderlinerSpan:
    label: str  # the underliner code, e.g. "1+2" or "TR"
    first_word: int  # the word that opens it
    last_word: int  # the word whose bare tag closes it


def underliner_spans(markup: Markup, channel: Channel) -> list[UnderlinerSpan]:
    """Every closed underliner of ``channel``, in order (validated markup closes them all)."""
    spans = []
    opened: tuple[int, str] | None = None
    for index, word in enumerate(markup.words):
        attribute = word.get(channel.value)
        if attribute is None:
            continue
        if attribute.is_bare and opened is not None:
            spans.append(UnderlinerSpan(opened[1], opened[0], index))
            opened = None
        elif attribute.value is not None and not is_baton(attribute.value):
            opened = (index, attribute.value)
    return spans
