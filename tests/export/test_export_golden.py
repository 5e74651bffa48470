"""Golden files: the BML and the mouth cues of the Figure 6 golden schedule, so any
change to an exporter's output is seen in review. Set UPDATE_GOLDEN=1 to rewrite them; on a
mismatch the actual output is written beside the golden one (``NAME.actual.txt``, git-ignored)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from ruth_engine.export.bml import export_bml
from ruth_engine.export.mouth_cues import export_json
from ruth_engine.schedule.io import load_schedule

GOLDEN = Path(__file__).parents[1] / "golden"
SCHEDULE = GOLDEN / "schedule" / "figure6.kal.schedule.json"


CASES = {
    "figure6.bml.xml": export_bml,
    "figure6.mouth-cues.json": export_json,
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_matches_the_golden_file(name: str) -> None:
    actual = CASES[name](load_schedule(SCHEDULE))
    golden = GOLDEN / "export" / name
    if os.environ.get("UPDATE_GOLDEN") == "1":
        golden.write_bytes(actual)
    beside = golden.with_name(f"{name}.actual.txt")
    if actual != golden.read_bytes():
        beside.write_bytes(actual)
        pytest.fail(f"{name} differs from its golden file; the actual output is in {beside}")
    beside.unlink(missing_ok=True)
