"""Golden problem listing for a file that breaks many rules at once.

Set UPDATE_GOLDEN=1 to rewrite the expected listing; on a mismatch the actual listing is
written beside it (``.actual.txt``) for diffing.
"""

from __future__ import annotations

import os
from pathlib import Path

from ruth_engine.markup.reader import parse_markup
from ruth_engine.markup.validate import check_markup

GOLDEN = Path(__file__).parents[1] / "golden" / "markup"


def listing(name: str) -> str:
    text = (GOLDEN / name).read_text(encoding="utf-8")
    problems = check_markup(parse_markup(text, name))
    return "".join(f"{problem}\n" for problem in problems)


def test_bad_markup_listing() -> None:
    actual = listing("bad_markup.txt")
    expected_path = GOLDEN / "bad_markup.expected.txt"
    actual_path = GOLDEN / "bad_markup.actual.txt"
    if os.environ.get("UPDATE_GOLDEN") == "1":
        expected_path.write_text(actual, encoding="utf-8")
    expected = expected_path.read_text(encoding="utf-8")
    if actual != expected:
        actual_path.write_text(actual, encoding="utf-8")
    else:
        actual_path.unlink(missing_ok=True)
    assert actual == expected, f"problem listing differs; see {actual_path}"
