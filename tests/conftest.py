"""Shared fixtures. Tests that need the real Festival are marked ``festival``; they are
skipped, with the reason printed, only where Festival is not installed."""

from __future__ import annotations

import shutil
from collections.abc import Iterator

import pytest

from ruth_engine.speech.festival import FestivalProcess

FESTIVAL_MISSING = shutil.which("festival") is None


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if not FESTIVAL_MISSING:
        return
    skip = pytest.mark.skip(reason="Festival is not installed: run `make setup`")
    for item in items:
        if "festival" in item.keywords:
            item.add_marker(skip)


@pytest.fixture(scope="session")
def festival() -> Iterator[FestivalProcess]:
    """One Festival child for the whole session, as the CLI and workbench use it."""
    with FestivalProcess() as process:
        yield process
