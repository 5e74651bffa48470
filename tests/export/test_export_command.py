"""``ruth export``: --animate coded drives the face by the coder's actions; bad input is
refused with exit 2 and leaves no file."""

from __future__ import annotations

import shutil
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

from ruth_engine.schedule.io import load_schedule, save_schedule
from ruth_engine.schedule.model import CodedAction

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "interchange"
RUN = [sys.executable, "-m", "ruth_engine"]


def ruth(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*RUN, *args], capture_output=True, text=True, timeout=300)


def test_animate_coded_follows_the_coding(tmp_path: Path) -> None:
    schedule = load_schedule(FIXTURES / "mixed.schedule.json")
    coded = (CodedAction("brow", "4*", "baton", "brow_batons", None, 2.5, None),)
    save_schedule(replace(schedule, coded=coded), tmp_path / "schedule.json")
    shutil.copy(FIXTURES / "speech.wav", tmp_path / "speech.wav")
    out = tmp_path / "coded.csv"
    done = ruth("export", "arkit", str(tmp_path / "schedule.json"), "-o", str(out),
                "--animate", "coded", "--fps", "50")
    assert done.returncode == 0, done.stderr
    rows = [r.split(",") for r in out.read_text().splitlines()]
    down = [float(r[rows[0].index("BrowDownLeft")]) for r in rows[1:]]
    assert down[125] > 0.5  # 2.5 s: the coded frown baton
    assert down[40] == 0.0  # 0.8 s: the rules' frown baton is not the coding
    rule = tmp_path / "rule.csv"
    assert ruth("export", "arkit", str(tmp_path / "schedule.json"), "-o", str(rule),
                "--fps", "50").returncode == 0
    rule_down = [float(r[rows[0].index("BrowDownLeft")]) for r in
                 (x.split(",") for x in rule.read_text().splitlines()[1:])]
    assert rule_down[40] > 0.5 and rule_down[125] == 0.0


def test_bad_input_is_refused_and_nothing_is_written(tmp_path: Path) -> None:
    schedule = FIXTURES / "mixed.schedule.json"
    out = tmp_path / "x.glb"
    done = ruth("export", "gltf", str(schedule), "-o", str(out), "--fps", "-3")
    assert done.returncode == 2 and "--fps -3.0: expected a frame rate above 0" in done.stderr
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "ruth-schedule", "version": 1,')
    done = ruth("export", "bml", str(bad), "-o", str(out))
    assert done.returncode == 2 and "bad.json" in done.stderr
    lonely = tmp_path / "lonely"
    lonely.mkdir()
    shutil.copy(schedule, lonely / "schedule.json")  # no speech.wav beside it
    done = ruth("export", "web", str(lonely / "schedule.json"), "-o", str(tmp_path / "page"))
    assert done.returncode == 2 and "speech.wav: the schedule's audio is missing" in done.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.json", "lonely"]
