"""The paper's set-up: an application piped into a RUTH running in parallel
(``ruth eliza | ruth live --headless``, ``ruth feedback | ruth live --headless``), with the
real Festival; every request finishes without an error and the pipe ends by itself."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

RUTH = [sys.executable, "-m", "ruth_engine"]


def pipe(producer: list[str], user_input: str, timeout: float = 180) -> tuple[list[dict[str, object]], str]:
    live = subprocess.Popen([*RUTH, "live", "--headless"], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    app = subprocess.Popen([*RUTH, *producer], stdin=subprocess.PIPE, stdout=live.stdin,
                           stderr=subprocess.PIPE)
    assert live.stdin is not None
    live.stdin.close()  # the producer holds the pipe now: its exit ends RUTH's input
    live.stdin = None
    _, app_err = app.communicate(user_input.encode(), timeout=timeout)
    out, err = live.communicate(timeout=timeout)
    assert app.returncode == 0, app_err.decode()
    assert live.returncode == 0, err.decode()
    return [json.loads(line) for line in out.decode().splitlines()], app_err.decode()


def check_all_finished(events: list[dict[str, object]], count: int) -> None:
    assert not [e for e in events if e["event"] == "error"], events
    assert [e["id"] for e in events if e["event"] == "finished"] == list(range(1, count + 1))


@pytest.mark.festival
def test_eliza_piped_into_ruth_live() -> None:
    lines = ("Hello there\nI need a quiet weekend by the lake\nI feel tired of my 2 noisy "
             "neighbours\nbecause they can't stop singing\nMy sister thinks I'm grumpy\nbye\n")
    events, err = pipe(["eliza", "--seed", "4"], lines)
    check_all_finished(events, 7)  # the greeting and six responses
    assert err.count("eliza: synthesize ((") == 7  # each command shown before it is sent


@pytest.mark.festival
def test_feedback_piped_into_ruth_live(tmp_path: Path) -> None:
    events, err = pipe(["feedback", "--every", "0.4", "--count", "5", "--seed", "9",
                        "--out", str(tmp_path)], "")
    check_all_finished(events, 5)
    assert len(list(tmp_path.glob("feedback-*.json"))) == 5
    assert err.count("feedback: play ") == 5
