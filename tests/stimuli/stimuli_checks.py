"""What a finished stimulus folder must hold, checked with independent readers."""

from __future__ import annotations

import csv
import hashlib
from collections import Counter
from pathlib import Path

import av


def read_csv(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as handle:
        return list(csv.DictReader(handle))


def check_stimuli(out: Path, items: list[str], conditions: list[str]) -> list[dict[str, str]]:
    """Every item x condition file exists, plays, and is in the manifest once with its
    checksum; every list is a proper Latin square. Returns the manifest's rows."""
    rows = read_csv(out / "manifest.csv")
    assert Counter((r["item"], r["condition"]) for r in rows) == Counter(
        (i, c) for i in items for c in conditions)
    for row in rows:
        path = out / row["file"]
        assert hashlib.sha256(path.read_bytes()).hexdigest() == row["sha256"]
        with av.open(str(path)) as container:
            video, audio = container.streams.video[0], container.streams.audio[0]
            frames = sum(1 for _ in container.decode(video))
            assert frames >= 5
            assert abs(frames / float(video.average_rate) - float(row["duration_s"])) < 0.15
            assert audio.codec_context.name == "aac"
    lists = sorted((out / "lists").glob("list-*.csv"))
    assert len(lists) == len(conditions)
    seen: Counter[tuple[str, str]] = Counter()
    for path in lists:
        entries = read_csv(path)
        assert sorted(e["item"] for e in entries) == sorted(items)
        per_condition = Counter(e["condition"] for e in entries)
        assert set(per_condition) == set(conditions)
        assert len(set(per_condition.values())) == 1
        assert [int(e["position"]) for e in entries] == list(range(1, len(items) + 1))
        assert all((out / e["file"]).is_file() for e in entries)
        seen.update((e["item"], e["condition"]) for e in entries)
    assert set(seen.values()) == {1} and len(seen) == len(items) * len(conditions)
    return rows
