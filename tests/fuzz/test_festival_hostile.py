"""The real Festival, stopped mid-request (SIGSTOP) and run with a hostile TMPDIR: the
watchdog on progress restarts it well under a minute, and temporary paths never depend on
the environment."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from ruth_engine.errors import FestivalError
from ruth_engine.markup.reader import parse_markup
from ruth_engine.speech.festival import FestivalProcess
from ruth_engine.speech.synthesize import synthesize

pytestmark = pytest.mark.festival

SENTENCE = '((the ()) (odds ((accent "H*"))) (are ()) (long ((accent "H*") (tone "L-L%"))))'
EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "figure6.ruth"


def _long_markup(words: int) -> str:
    body = " ".join(f"(word{n % 10} ())" for n in range(words - 1))
    return f'({body} (end ((accent "H*") (tone "L-L%"))))'.replace("word", "w")


def test_a_stopped_festival_is_restarted_within_seconds() -> None:
    with FestivalProcess() as festival:
        synthesize(parse_markup(SENTENCE), festival=festival)  # loaded and answering
        assert festival._proc is not None
        pid = festival._proc.pid
        failure: list[BaseException] = []

        def long_request() -> None:
            try:
                synthesize(parse_markup(_long_markup(1500)), festival=festival)
            except BaseException as exc:  # noqa: BLE001 - the test reads it
                failure.append(exc)
        worker = threading.Thread(target=long_request)
        started = time.monotonic()
        worker.start()
        time.sleep(0.3)  # the request is in Festival's hands
        os.kill(pid, signal.SIGSTOP)
        worker.join(60)
        took = time.monotonic() - started
        assert not worker.is_alive()
        assert failure and isinstance(failure[0], FestivalError), failure
        assert "stopped making progress" in str(failure[0])
        assert took < 30, f"recovered after {took:.1f} s"
        again = synthesize(parse_markup(SENTENCE), festival=festival)  # a fresh Festival
        assert festival._proc is not None and festival._proc.pid != pid
        assert [w.text for w in again.utterance.words] == ["the", "odds", "are", "long"]
        assert not Path(f"/proc/{pid}").exists() or "Z" in Path(f"/proc/{pid}/stat").read_text()


@pytest.mark.parametrize("name", ["tmp ü", 'tmp "quoted" $(touch PWNED)', "tmp\nnewline",
                                  "-leading dash", "tmp\\back'slash"])
def test_synth_works_whatever_tmpdir_is(tmp_path: Path, name: str) -> None:
    tmpdir = tmp_path / name
    tmpdir.mkdir()
    out = tmp_path / "out"
    env = dict(os.environ, TMPDIR=str(tmpdir))
    run = subprocess.run([sys.executable, "-m", "ruth_engine", "synth", str(EXAMPLE), "-o",
                          str(out)], capture_output=True, text=True, timeout=300, env=env,
                         cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert (out / "speech.wav").stat().st_size > 10_000
    assert not list(tmp_path.rglob("PWNED"))
