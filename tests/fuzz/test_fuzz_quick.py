"""A quick run of the mutation fuzzer (tests/fuzz/fuzzing.py): 30 files of each kind must
each give a result or a clean error, within the time limit, with no partial output and no
payload run. `make fuzz` runs 10,000 of each."""

from __future__ import annotations

from fuzzing import KINDS, fuzz


def test_mutated_files_of_every_kind_give_a_result_or_a_clean_error() -> None:
    lines: list[str] = []
    results = fuzz(30, seed=20261217, report=lines.append)
    assert [c.kind for c in results] == list(KINDS)
    assert all(c.cases == 30 for c in results)
    assert sum(c.failed for c in results) == 0, "\n".join(lines)
    assert lines[-1] == "payloads executed: 0"
    # the mutations reach both outcomes, so the run tests something
    assert sum(c.results for c in results) > 0 and sum(c.clean_errors for c in results) > 0
