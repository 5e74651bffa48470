"""check_workers' verdicts from the workers' replies, without a cluster."""

from __future__ import annotations

from typing import Any

import pytest

from ruth_engine.executor import ClusterError, check_workers, code_digest


class Replies:
    """A Dask client whose ``run`` answers what each worker would have."""

    def __init__(self, replies: dict[str, Any]) -> None:
        self.replies = replies
        self.calls: list[tuple[Any, ...]] = []

    def run(self, *args: Any, **kwargs: Any) -> dict[str, Any]:
        self.calls.append((*args, kwargs))
        return self.replies


def test_a_worker_that_cannot_even_run_the_check_is_named() -> None:
    # What a worker with an older checkout answers: the check names a function it lacks.
    client = Replies({"tcp://127.0.0.1:40001": "",
                      "tcp://127.0.0.1:40002": AttributeError("Can't get attribute 'check'")})
    with pytest.raises(ClusterError, match=r"1 of 2 Dask workers cannot run this") as error:
        check_workers(client, None)
    assert ("tcp://127.0.0.1:40002: cannot run this RUTH's check (AttributeError: Can't get "
            "attribute 'check'): it runs other RUTH code") in str(error.value)
    assert client.calls[0][3] == code_digest()
    assert client.calls[0][-1] == {"on_error": "return"}


def test_fit_workers_pass_and_none_is_refused() -> None:
    check_workers(Replies({"tcp://127.0.0.1:40001": ""}), None)
    with pytest.raises(ClusterError, match="the Dask cluster has no workers"):
        check_workers(Replies({}), None)
