"""The small design of stimuli_support.py, in a fresh folder."""

from __future__ import annotations

from pathlib import Path

import pytest

from stimuli_support import make_design


@pytest.fixture()
def design_file(tmp_path: Path) -> Path:
    return make_design(tmp_path / "design")
