"""Counterbalanced presentation lists: a Latin square over conditions.

With C conditions and N items (N a multiple of C) there are C lists. List ``l`` gives item
``i`` condition ``(i + l) mod C``, so each list holds every item exactly once and every
condition N/C times, and across the lists every item is seen in every condition exactly
once (each participant sees one list: no item twice). The presentation order of each list
is shuffled with its own generator, seeded from the design's seed and the list's number,
so the lists are the same on every run and machine.
"""

from __future__ import annotations

import random

from ruth_engine.errors import RuthError

Slot = tuple[int, int]  # (item index, condition index)


class LatinSquareError(RuthError):
    """Items that cannot be spread evenly over the conditions."""


def latin_square_lists(n_items: int, n_conditions: int, seed: int) -> list[list[Slot]]:
    """The ``n_conditions`` lists, each in its presentation order."""
    if n_conditions < 1 or n_items < 1:
        raise LatinSquareError(f"a Latin square needs items and conditions, not {n_items} "
                               f"items and {n_conditions} conditions")
    if n_items % n_conditions:
        raise LatinSquareError(f"{n_items} items cannot be spread evenly over {n_conditions} "
                               f"conditions: a Latin square needs a multiple of {n_conditions}")
    lists = []
    for number in range(n_conditions):
        slots = [(item, (item + number) % n_conditions) for item in range(n_items)]
        random.Random(f"ruth-latin-square/{seed}/{number}").shuffle(slots)
        lists.append(slots)
    return lists
