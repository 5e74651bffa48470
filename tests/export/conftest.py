"""Fixtures for the exporters: a held-out schedule (tests/fixtures/interchange/mixed.ruth, said
by Festival's kal voice) with a brow raise baton, a frown baton, a smile underliner, a blink,
jogs and bilabials; and the node tools (Khronos' validator, three.js) that make setup installs."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from ruth_engine.schedule.io import load_schedule
from ruth_engine.schedule.model import Schedule

ROOT = Path(__file__).resolve().parents[2]
FIXTURES = ROOT / "tests" / "fixtures" / "interchange"
SCHEDULE = FIXTURES / "mixed.schedule.json"
NODE_TOOLS = ROOT / "tools" / "node"


@pytest.fixture(scope="session")
def schedule() -> Schedule:
    return load_schedule(SCHEDULE)


@pytest.fixture(scope="session")
def node() -> str:
    exe = shutil.which("node")
    if exe is None:
        pytest.skip("Node.js is not installed (Debian: apt-get install nodejs npm)")
    assert (NODE_TOOLS / "node_modules" / "gltf-validator").is_dir(), (
        "the npm packages are missing: run `make setup` (npm ci in tools/node)")
    return exe
