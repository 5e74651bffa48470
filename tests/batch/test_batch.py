"""`ruth batch` on a small real corpus: parallel, failures reported, resumable."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from ruth_engine.batch import MARKER, discover, read_annotation

pytestmark = pytest.mark.festival

RECORDINGS = Path(__file__).resolve().parents[1] / "fixtures" / "recordings"
BOBBY = """((Bobby ((accent "H*") (brow "1+2") (jog "D*")))
 (ripped ((accent "H*") (tone "L-")))
 (the ())
 (ledger ((accent "L+H*") (tone "L-L%") (brow) (blink))))
"""


@pytest.fixture()
def corpus(tmp_path: Path) -> Path:
    root = tmp_path / "corpus"
    (root / "speaker2").mkdir(parents=True)
    shutil.copy(RECORDINGS / "bobby.wav", root / "bobby.wav")
    (root / "bobby.ruth").write_text(BOBBY)
    shutil.copy(RECORDINGS / "mary.wav", root / "speaker2" / "mary.wav")
    (root / "speaker2" / "mary.txt").write_text("Mary rolled the barrel\n")
    shutil.copy(RECORDINGS / "damon_set_test.wav", root / "speaker2" / "damon.wav")
    shutil.copy(RECORDINGS / "damon_set_test.TextGrid", root / "speaker2" / "damon.TextGrid")
    shutil.copy(RECORDINGS / "mary.wav", root / "no-annotation.wav")
    shutil.copy(RECORDINGS / "mary.wav", root / "wrong.wav")
    (root / "wrong.txt").write_text("Bobby ripped the ledger\n")  # not what mary.wav says
    return root


def ruth(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "ruth_engine", *args], capture_output=True,
                          text=True, timeout=600)


def test_batch_aligns_reports_failures_and_resumes(corpus: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    first = ruth("batch", str(corpus), "-o", str(out), "--jobs", "2")
    assert first.returncode == 1, first.stderr  # two items fail, the rest are done
    assert "3 done, 0 skipped (finished before), 2 failed" in first.stdout
    assert "batch: 4/4 items" in first.stderr  # items run (one has no annotation), not frames
    report = {o["name"]: o for o in json.loads((out / "batch-report.json").read_text())}
    assert {n: o["status"] for n, o in report.items()} == {
        "bobby": "done", "speaker2/mary": "done", "speaker2/damon": "done",
        "no-annotation": "failed", "wrong": "failed"}
    assert "no annotation beside it" in report["no-annotation"]["message"]
    assert "does not fit the recording" in report["wrong"]["message"]
    assert not (out / "wrong").exists()  # a failed item leaves no folder behind
    bobby = json.loads((out / "bobby" / "schedule.json").read_text())
    assert bobby["audio"] == "bobby.wav"
    assert {a["label"] for a in bobby["actions"]} == {"1+2", "D*", "blink"}
    assert (out / "speaker2" / "mary" / "tracks.json").exists()

    again = ruth("batch", str(corpus), "-o", str(out))
    assert "0 done, 3 skipped (finished before), 2 failed" in again.stdout

    (corpus / "bobby.ruth").write_text(BOBBY.replace('(jog "D*")', '(jog "U*")'))
    third = ruth("batch", str(corpus), "-o", str(out))
    assert "1 done, 2 skipped (finished before), 2 failed" in third.stdout
    labels = {a["label"] for a in json.loads((out / "bobby" / "schedule.json").read_text())["actions"]}
    assert "U*" in labels


def test_batch_video(corpus: Path, tmp_path: Path) -> None:
    for extra in ("no-annotation.wav", "wrong.wav", "wrong.txt"):
        (corpus / extra).unlink()
    shutil.rmtree(corpus / "speaker2")
    out = tmp_path / "out"
    result = ruth("batch", str(corpus), "-o", str(out), "--video", "--jobs", "1")
    assert result.returncode == 0, result.stderr
    assert (out / "bobby" / "video.mp4").stat().st_size > 1000
    assert (out / "bobby" / MARKER).exists()


def test_missing_corpus_is_bad_input(tmp_path: Path) -> None:
    result = ruth("batch", str(tmp_path / "nope"), "-o", str(tmp_path / "out"))
    assert result.returncode == 2
    assert "no such corpus folder" in result.stderr


def test_discover_prefers_markup_and_names_items_by_path(corpus: Path) -> None:
    (corpus / "bobby.txt").write_text("Bobby ripped the ledger")
    items, orphans = discover(corpus)
    by_name = {i.name: i for i in items}
    assert by_name["bobby"].annotation.suffix == ".ruth"
    assert by_name["speaker2/damon"].annotation.suffix == ".TextGrid"
    assert [o.name for o in orphans] == ["no-annotation"]


def test_a_textgrid_of_words_only_is_read_as_a_transcript(corpus: Path) -> None:
    markup, plain = read_annotation(corpus / "speaker2" / "damon.TextGrid")
    assert plain
    assert [w.text.lower() for w in markup.words][:2] == ["damon", "fried"]
