"""Every EAF (and ETF template) the project writes validates against ELAN's EAF 3.0 schema."""

from __future__ import annotations

from pathlib import Path

import pytest
import xmlschema

from ruth_engine.tiers.eaf import save_eaf
from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier, TierSet

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = xmlschema.XMLSchema(str(ROOT / "tests" / "fixtures" / "schemas" / "EAFv3.0.xsd"))


def _errors(path: Path) -> list[str]:
    return [str(e) for e in SCHEMA.iter_errors(str(path))][:3]


@pytest.mark.parametrize("template", sorted((ROOT / "corpora_templates").glob("*.etf")))
def test_shipped_templates_validate(template: Path) -> None:
    assert _errors(template) == []


def test_written_eaf_validates(tmp_path: Path) -> None:
    tierset = TierSet(0.0, 2.0, (
        IntervalTier("words", (Interval(0.1, 0.5, "far"), Interval(0.5, 1.1, "greater"))),
        PointTier("tones", (Point(0.3, "L+H*"), Point(1.1, "L-L%"))),
        IntervalTier("brow", (Interval(0.1, 1.1, "1+2"),)),
    ))
    path = tmp_path / "x.eaf"
    save_eaf(tierset, path, media=tmp_path / "x.wav")
    assert _errors(path) == []


def test_the_schema_catches_a_broken_file(tmp_path: Path) -> None:
    """The check can fail: an annotation with no time slots is refused."""
    path = tmp_path / "broken.eaf"
    path.write_text('<?xml version="1.0" encoding="UTF-8"?>\n<ANNOTATION_DOCUMENT AUTHOR="" '
                    'DATE="2026-01-01T00:00:00+00:00" FORMAT="3.0" VERSION="3.0"><HEADER/>'
                    '<TIME_ORDER/><TIER TIER_ID="w" LINGUISTIC_TYPE_REF="t"><ANNOTATION>'
                    '<ALIGNABLE_ANNOTATION ANNOTATION_ID="a1"><ANNOTATION_VALUE>x'
                    '</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION></TIER>'
                    '</ANNOTATION_DOCUMENT>')
    assert _errors(path) != []
