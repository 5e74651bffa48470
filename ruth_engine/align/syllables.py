"""Aligned phones of one word -> the lexicon's syllables.

pocketsphinx may have chosen another pronunciation than Festival's lexicon gives
("and" as ``ae n`` or ``ah n d``), so phones are matched to the lexicon's by edit
distance; a phone with no counterpart joins the syllable of the phone before it.
"""

from __future__ import annotations

import operator
from collections.abc import Callable, Sequence

from ruth_engine.align.lexicon import Pronunciation, same_phone


def syllable_of_phones(aligned: Sequence[str], pronunciation: Pronunciation) -> list[int]:
    """For each aligned phone, the index of its syllable in ``pronunciation``."""
    lexical = [(p, k) for k, s in enumerate(pronunciation) for p in s.phones]
    if len(lexical) == len(aligned):
        return [k for _, k in lexical]
    matched = _match(aligned, [p for p, _ in lexical])
    out: list[int] = []
    for i in range(len(aligned)):
        j = matched.get(i)
        out.append(lexical[j][1] if j is not None else (out[-1] if out else 0))
    return _monotone(out)


def _match(a: Sequence[str], b: Sequence[str]) -> dict[int, int]:
    """Aligned index -> lexical index for substituted or equal pairs of a minimal edit."""
    return edit_pairs(a, b, lambda x, y: same_phone(y, x))


def edit_pairs(a: Sequence[str], b: Sequence[str],
               same: Callable[[str, str], bool] = operator.eq) -> dict[int, int]:
    """Index in ``a`` -> index in ``b`` for the equal or substituted pairs of a minimal
    edit (Levenshtein) between the two sequences."""
    n, m = len(a), len(b)
    cost = [[i + j if i == 0 or j == 0 else 0 for j in range(m + 1)] for i in range(n + 1)]
    for i in range(1, n + 1):
        for j in range(1, m + 1):
            cost[i][j] = min(cost[i - 1][j - 1] + (not same(a[i - 1], b[j - 1])),
                             cost[i - 1][j] + 1, cost[i][j - 1] + 1)
    pairs: dict[int, int] = {}
    i, j = n, m
    while i > 0 and j > 0:
        if cost[i][j] == cost[i - 1][j - 1] + (not same(a[i - 1], b[j - 1])):
            pairs[i - 1] = j - 1
            i, j = i - 1, j - 1
        elif cost[i][j] == cost[i - 1][j] + 1:
            i -= 1
        else:
            j -= 1
    return pairs


def _monotone(indices: list[int]) -> list[int]:
    for i in range(1, len(indices)):
        indices[i] = max(indices[i], indices[i - 1])
    return indices
