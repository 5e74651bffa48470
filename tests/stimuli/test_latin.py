"""The Latin square's promises, for any size and seed (hypothesis)."""

from __future__ import annotations

from collections import Counter

import pytest
from hypothesis import given
from hypothesis import strategies as st

from ruth_engine.stimuli.latin import LatinSquareError, latin_square_lists

sizes = st.integers(1, 12).flatmap(
    lambda c: st.tuples(st.integers(1, 5).map(lambda k: k * c), st.just(c)))
seeds = st.integers(-2**63, 2**63)


@given(sizes, seeds)
def test_each_list_has_every_item_once_and_every_condition_equally_often(
        size: tuple[int, int], seed: int) -> None:
    n_items, n_conditions = size
    lists = latin_square_lists(n_items, n_conditions, seed)
    assert len(lists) == n_conditions
    for slots in lists:
        assert sorted(i for i, _ in slots) == list(range(n_items))
        per_condition = Counter(c for _, c in slots)
        assert set(per_condition) == set(range(n_conditions))
        assert set(per_condition.values()) == {n_items // n_conditions}


@given(sizes, seeds)
def test_across_the_lists_every_item_is_seen_in_every_condition_once(
        size: tuple[int, int], seed: int) -> None:
    n_items, n_conditions = size
    seen = Counter(slot for slots in latin_square_lists(n_items, n_conditions, seed)
                   for slot in slots)
    assert set(seen) == {(i, c) for i in range(n_items) for c in range(n_conditions)}
    assert set(seen.values()) == {1}


@given(sizes, seeds)
def test_the_same_seed_gives_the_same_lists(size: tuple[int, int], seed: int) -> None:
    assert latin_square_lists(*size, seed) == latin_square_lists(*size, seed)


def test_orders_are_shuffled_per_list_and_by_seed() -> None:
    lists = latin_square_lists(24, 4, seed=1)
    orders = [[i for i, _ in slots] for slots in lists]
    assert all(order != sorted(order) for order in orders)
    assert len({tuple(order) for order in orders}) == 4  # each list its own order
    assert latin_square_lists(24, 4, seed=2) != lists


@given(st.integers(2, 12), st.integers(1, 60))
def test_items_that_cannot_balance_are_refused(n_conditions: int, n_items: int) -> None:
    if n_items % n_conditions == 0:
        latin_square_lists(n_items, n_conditions, 0)
    else:
        with pytest.raises(LatinSquareError, match="multiple of"):
            latin_square_lists(n_items, n_conditions, 0)
