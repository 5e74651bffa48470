"""A corpus template's ``language`` and ``aligner`` (issue 10, item 2): resolved to
eSpeak's name as ``ruth align --language`` does, refused with the file and line if wrong."""

from __future__ import annotations

from pathlib import Path

import pytest

from ruth_engine.tiers.errors import TierFormatError
from ruth_engine.tiers.template import load_template

TIERS = '\n[[tiers]]\nname = "words"\ntype = "interval"\n'


def template(folder: Path, head: str) -> Path:
    path = folder / "corpus.toml"
    path.write_text(f'name = "corpus"\n{head}\n{TIERS}', "utf-8")
    return path


def test_a_template_names_its_language_and_aligner(tmp_path: Path) -> None:
    t = load_template(str(template(tmp_path, 'language = "german"\naligner = "praat"')))
    assert (t.language, t.aligner) == ("German", "praat")
    assert load_template(str(template(tmp_path, 'language = "English"'))).language == \
        "English (America)"


def test_the_shipped_templates_are_english_by_default() -> None:
    t = load_template("ruth-coding")
    assert (t.language, t.aligner) == (None, None)


@pytest.mark.parametrize("head, line, expected", [
    ('language = "Klingon"', 2, "not one eSpeak speaks"),
    ('language = "Spanish"', 2, "ambiguous"),
    ('aligner = "mfa"', 2, "expected \"sphinx\""),
    ('language = "French (France)"\naligner = "sphinx"', 3, "English only"),
])
def test_a_wrong_language_or_aligner_names_the_line(tmp_path: Path, head: str, line: int,
                                                    expected: str) -> None:
    path = template(tmp_path, head)
    with pytest.raises(TierFormatError, match=expected) as caught:
        load_template(str(path))
    assert caught.value.line == line and str(caught.value).startswith(f"{path}:{line}:")


def test_a_language_that_is_not_text_is_refused(tmp_path: Path) -> None:
    with pytest.raises(TierFormatError, match="expected a language name") as caught:
        load_template(str(template(tmp_path, "language = 3")))
    assert caught.value.line == 2
