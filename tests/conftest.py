"""Shared fixtures. Tests that need the real Festival are marked ``festival``; they are
skipped, with the reason printed, only where Festival is not installed."""

from __future__ import annotations

import os
import shutil
from collections.abc import Iterator

import pytest
from hypothesis import settings

from ruth_engine.speech.festival import FestivalProcess

FESTIVAL_MISSING = shutil.which("festival") is None

# In CI (CI=true) Hypothesis draws the same examples every run, so that a submission's CI
# result does not hang on a lucky draw; at a developer's desk it draws afresh each run
# and so goes on looking for new failing cases (found so: the EAF '-points' tier bug).
settings.register_profile("ci", derandomize=True)
if os.environ.get("CI") == "true":
    settings.load_profile("ci")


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
