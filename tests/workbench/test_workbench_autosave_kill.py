"""Recovery after a crash, as a user meets it: the workbench (a child process, real
Festival) makes an edit, autosaves it, is killed with SIGKILL; the next start offers the
edit and, told to take it, shows it; until those edits are saved or discarded, their
recovery file stays."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from ruth_engine.markup.reader import read_markup
from workbench.autosave import STATE_ENV, recovery_path
from workbench_fakes import EXAMPLE

pytestmark = pytest.mark.festival


def start(args: list[str], env: dict[str, str], log: Path) -> subprocess.Popen[bytes]:
    with log.open("wb") as out:
        return subprocess.Popen([sys.executable, "-m", "workbench", *args], stdout=out,
                                stderr=subprocess.STDOUT, env=env)


def wait_for(check: object, timeout_s: float, what: str) -> None:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if check():  # type: ignore[operator]
            return
        time.sleep(0.1)
    raise AssertionError(f"waited {timeout_s:.0f} s for {what}")


def test_kill_9_mid_edit_loses_nothing_older_than_a_few_seconds(tmp_path: Path) -> None:
    doc = tmp_path / "fig6.ruth"
    doc.write_text(EXAMPLE.read_text("utf-8"), "utf-8")
    past = time.time() - 60
    os.utime(doc, (past, past))
    env = dict(os.environ, **{STATE_ENV: str(tmp_path / "state")})
    recovery = recovery_path(doc, tmp_path / "state")
    log = tmp_path / "first.log"
    child = start(["--voice", "kal", "--test-edit", "3:accent=H*", str(doc)], env, log)
    try:
        wait_for(lambda: "test edit 3:accent=H*" in log.read_text("utf-8"), 60,
                 f"the edit; the log: {log}")
        edited_at = time.monotonic()
        wait_for(recovery.exists, 10, "the autosave")
        assert time.monotonic() - edited_at < 3.0, "autosave took longer than a few seconds"
    finally:
        os.kill(child.pid, signal.SIGKILL)
        child.wait(10)
    assert child.returncode == -signal.SIGKILL
    assert recovery.exists(), "a crash must leave the recovery file"

    markup_out = tmp_path / "after.ruth"
    second = subprocess.run([sys.executable, "-m", "workbench", "--voice", "kal", "--recover",
                             "--screenshot", str(tmp_path / "recovered.png"),
                             "--test-markup-out", str(markup_out), str(doc)],
                            capture_output=True, text=True, timeout=120, env=env)
    assert second.returncode == 0, second.stderr
    assert f"unsaved edits were autosaved to {recovery}; recovering them" in second.stdout
    recovered = read_markup(markup_out)
    assert recovered.words[3].text == "any" and recovered.words[3].value("accent") == "H*"
    assert read_markup(doc).words[3].value("accent") is None  # the file itself untouched
    # recovered but neither saved nor discarded (issue 8): the recovery file stays
    assert recovery.exists(), "recovered edits not yet saved keep their recovery file"
