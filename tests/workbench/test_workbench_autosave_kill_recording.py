"""Recovery of an untitled recording after kill -9, as a user meets it: a recording with
no transcript beside it, its words typed, is aligned (the real aligner), coded (an accent
added) and autosaved; the workbench is killed with SIGKILL. Opening the same .wav again
offers its coding at once, without the transcript being typed again, with every coded
time; and the recovery file stays until the edits are saved or discarded."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from ruth_engine.markup.reader import read_markup
from ruth_engine.tiers.textgrid import load_textgrid
from workbench.autosave import STATE_ENV, recovery_path
from workbench.docfile import load_document
from test_workbench_autosave_kill import start, wait_for

pytestmark = pytest.mark.festival
RECORDINGS = Path(__file__).resolve().parents[1] / "fixtures" / "recordings"


def test_kill_9_of_an_untitled_recording_then_its_wav_offers_the_coding(tmp_path: Path) -> None:
    audio = tmp_path / "take7.wav"
    shutil.copy(RECORDINGS / "bobby.wav", audio)
    past = time.time() - 60
    os.utime(audio, (past, past))
    env = dict(os.environ, **{STATE_ENV: str(tmp_path / "state")})
    recovery = recovery_path(audio, tmp_path / "state")
    log = tmp_path / "first.log"
    child = start(["--test-transcript", "bobby ripped the ledger", "--test-edit", "3:accent=H*",
                   str(audio)], env, log)
    try:
        wait_for(lambda: "test edit 3:accent=H*" in log.read_text("utf-8"), 90,
                 f"the edit; the log: {log}")
        wait_for(lambda: recovery.exists() and "H*" in recovery.read_text("utf-8"), 10,
                 "the autosave")
    finally:
        os.kill(child.pid, signal.SIGKILL)
        child.wait(10)
    assert child.returncode == -signal.SIGKILL
    saved = load_document(recovery)
    assert saved.coded and saved.tiers is not None

    out = tmp_path / "again.TextGrid"
    markup_out = tmp_path / "again.ruth"
    second = subprocess.run([sys.executable, "-m", "workbench", "--export", str(out),
                             "--test-markup-out", str(markup_out), str(audio)],
                            capture_output=True, text=True, timeout=180, env=env)
    assert second.returncode == 0, second.stdout + second.stderr
    assert f"unsaved edits were autosaved to {recovery}; recovering them" in second.stdout
    assert [w.text for w in read_markup(markup_out).words] == ["bobby", "ripped", "the",
                                                                "ledger"]
    assert read_markup(markup_out).words[3].value("accent") == "H*"
    exported = load_textgrid(out)
    for tier in saved.tiers.tiers:  # every coded time, to the digit, as autosaved
        if tier.items:
            assert exported.get(tier.name) == tier, tier.name
    assert recovery.exists(), "neither saved nor discarded: the recovery file stays"
