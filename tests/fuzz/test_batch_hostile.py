"""`ruth batch` against colliding names and a kill -9: no two inputs write one output, the
report has each input once, a rerun settles, and a killed batch leaves no process behind."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import soundfile

from ruth_engine.batch import Item, discover, refuse_collisions

RECORDINGS = Path(__file__).resolve().parents[1] / "fixtures" / "recordings"


def _take_corpus(root: Path) -> Path:
    root.mkdir(parents=True)
    shutil.copy(RECORDINGS / "mary.wav", root / "take.wav")
    samples, rate = soundfile.read(str(RECORDINGS / "mary.wav"))
    soundfile.write(str(root / "take.flac"), samples, rate)
    (root / "take.txt").write_text("Mary rolled the barrel\n")
    shutil.copy(RECORDINGS / "mary.wav", root / "mary.wav")
    (root / "mary.txt").write_text("Mary rolled the barrel\n")
    return root


def test_colliding_recordings_are_refused_before_anything_runs(tmp_path: Path) -> None:
    items, refused = discover(_take_corpus(tmp_path / "corpus"))
    assert [i.name for i in items] == ["mary"]
    assert sorted(o.name for o in refused) == ["take.flac", "take.wav"]
    for outcome in refused:
        assert outcome.status == "failed"
        assert "take.wav" in outcome.message and "take.flac" in outcome.message
        assert "would all be written to take/" in outcome.message


def test_a_folder_where_another_item_writes_a_file_is_refused(tmp_path: Path) -> None:
    a = Item("a", tmp_path / "a.wav", tmp_path / "a.txt")
    inside = Item("a/schedule.json", tmp_path / "a" / "schedule.json.wav", tmp_path / "x.txt")
    deeper = Item("a/tracks.json/x", tmp_path / "a/tracks.json/x.wav", tmp_path / "y.txt")
    report = Item("batch-report.json", tmp_path / "batch-report.json.wav", tmp_path / "z.txt")
    nested = Item("a/b", tmp_path / "a" / "b.wav", tmp_path / "a" / "b.txt")  # fine
    kept, refused = refuse_collisions([a, inside, deeper, report, nested])
    assert kept == [a, nested]
    messages = {o.name: o.message for o in refused}
    assert "a file of" in messages["a/schedule.json.wav"]
    assert "(a/tracks.json)" in messages["a/tracks.json/x.wav"]
    assert "the batch report" in messages["batch-report.json.wav"]


@pytest.mark.festival
def test_batch_report_is_exact_and_a_rerun_settles(tmp_path: Path) -> None:
    corpus, out = _take_corpus(tmp_path / "corpus"), tmp_path / "out"
    runs = [subprocess.run([sys.executable, "-m", "ruth_engine", "batch", str(corpus), "-o",
                            str(out), "--jobs", "2"], capture_output=True, text=True,
                           timeout=600) for _ in range(2)]
    assert runs[0].returncode == 1, runs[0].stderr
    assert "1 done, 0 skipped (finished before), 2 failed" in runs[0].stdout
    assert "0 done, 1 skipped (finished before), 2 failed" in runs[1].stdout  # nothing redone
    report = json.loads((out / "batch-report.json").read_text())
    assert [(o["name"], o["status"], o["output"]) for o in report] == [
        ("mary", "skipped", "mary"), ("take.flac", "failed", ""), ("take.wav", "failed", "")]
    assert not (out / "take").exists()


def _descendants(pid: int) -> set[int]:
    children: dict[int, list[int]] = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            ppid = int(stat.rsplit(")", 1)[1].split()[1])
            children.setdefault(ppid, []).append(int(entry.name))
    found, todo = set(), [pid]
    while todo:
        for child in children.get(todo.pop(), []):
            found.add(child)
            todo.append(child)
    return found


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


@pytest.mark.festival
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_killed_batch_leaves_no_worker_running(tmp_path: Path) -> None:
    corpus = tmp_path / "corpus"
    corpus.mkdir()
    for n in range(6):
        shutil.copy(RECORDINGS / "mary.wav", corpus / f"mary{n}.wav")
        (corpus / f"mary{n}.txt").write_text("Mary rolled the barrel\n")
    batch = subprocess.Popen([sys.executable, "-m", "ruth_engine", "batch", str(corpus), "-o",
                              str(tmp_path / "out"), "--jobs", "2"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    seen: set[int] = set()
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:  # wait for both workers and their Festivals
        seen |= _descendants(batch.pid)
        if len(seen) >= 4:
            break
        time.sleep(0.2)
    assert len(seen) >= 2, "the batch started no workers"
    os.kill(batch.pid, signal.SIGKILL)
    batch.wait()
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and any(_alive(p) for p in seen):
        time.sleep(0.1)
    left = [p for p in seen if _alive(p)]
    assert left == [], f"processes left after kill -9 of the batch: {left}"
