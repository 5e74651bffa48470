"""``ruth live --headless`` driven over stdin as a user's script drives it, with the real
Festival: synthesize, interrupt after a second, save, canned, broken markup, quit; and
end of input finishing the queue."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest

from ruth_engine.live.client import LiveClient
from ruth_engine.schedule.io import load_schedule

pytestmark = pytest.mark.festival

# Not in the repository's examples: a long utterance to interrupt, and a short one.
LONG = ('synthesize ((the ((accent "H*"))) (lighthouse ((accent "L+H*") (brow "1+2"))) '
        '(keeper ((accent "H*") (tone "L-"))) (rowed ((accent "H*"))) (slowly ()) '
        '(across ((accent "H*"))) (the ()) (harbour ((accent "!H*") (tone "L-") (brow))) '
        '(towards ((accent "H*"))) (the ()) (sleeping ((accent "H*") (jog "D*"))) '
        '(village ((accent "!H*") (tone "L-L%"))))')
SHORT = ('synthesize ((mangoes ((accent "H*") (jog "D*"))) (ripen ((accent "!H*"))) '
         '(quickly ((accent "L+H*") (tone "L-L%") (blink))))')


def test_synthesize_interrupt_save_canned_error_quit(tmp_path: Path) -> None:
    with LiveClient.start() as ruth:
        rid = ruth.send(LONG)
        started = ruth.wait_for(rid, "started", timeout_s=60)
        assert started.get("duration") > 3.0
        time.sleep(1.0)
        sent = time.monotonic()
        stop = ruth.send("interrupt")
        interrupted = ruth.wait_for(rid, "interrupted", timeout_s=5)
        latency = time.monotonic() - sent
        assert latency < 0.1, f"interrupted came {latency * 1000:.0f} ms after the command"
        assert 0.85 <= interrupted.get("played") <= 1.35 and abs(interrupted.t - interrupted.get("played")) < 1e-3
        ruth.wait_for(stop, "finished")
        # the face is back at rest: a status a little later says idle
        time.sleep(0.15)
        status = ruth.wait_for(ruth.send("status"), "finished")
        assert status.get("state") == "idle"

        saved_dir = tmp_path / "saved"
        saved = ruth.wait_for(ruth.send(f"save {saved_dir}"), "saved")
        assert saved.get("of") == rid
        assert sorted(p.name for p in saved_dir.iterdir()) == ["schedule.json", "speech.wav",
                                                                "utterance.ruth"]
        schedule = load_schedule(saved_dir / "schedule.json")
        assert [w.text for w in schedule.words][1] == "lighthouse"

        canned = ruth.send(f"canned {saved_dir}")
        c_started = ruth.wait_for(canned, "started")
        c_done = ruth.wait_for(canned, "finished", timeout_s=30)
        lasted = c_done.wall - c_started.wall
        assert abs(lasted - schedule.duration) < 0.1, (lasted, schedule.duration)
        assert abs(c_done.t - schedule.duration) < 1e-3

        bad = ruth.send_line('synthesize ((a ((accent "H*"))) (b ((accent "Q*") (tone "L-L%"))))')
        assert bad.event == "error" and bad.get("line") == 1 and bad.get("column") > 1
        assert "Q*" in bad.get("message")
        after = ruth.send(SHORT)  # the process went on
        assert ruth.wait_for(after, "finished", timeout_s=60).event == "finished"

        quit_id = ruth.send("quit")
        ruth.wait_for(quit_id, "finished")
        assert ruth.close() == 0


def test_end_of_input_finishes_the_queue_and_exits_0(tmp_path: Path) -> None:
    lines = "\n".join([SHORT, "say Bright kites drift over the quiet meadow.", SHORT]) + "\n"
    done = subprocess.run([sys.executable, "-m", "ruth_engine", "live", "--headless"],
                          input=lines.encode(), capture_output=True, timeout=120)
    assert done.returncode == 0, done.stderr.decode()
    events = [json.loads(line) for line in done.stdout.decode().splitlines()]
    finished = [e["id"] for e in events if e["event"] == "finished"]
    assert finished == [1, 2, 3]
    assert not [e for e in events if e["event"] == "error"]
    starts = {e["id"]: e["wall"] for e in events if e["event"] == "started"}
    ends = {e["id"]: e["wall"] for e in events if e["event"] == "finished"}
    gaps = [starts[i + 1] - ends[i] for i in (1, 2)]
    print(f"gaps between consecutive utterances: {[round(g * 1000) for g in gaps]} ms")
    assert max(gaps) < 0.1  # the next one was prepared while the previous played


def test_quit_with_the_input_still_open_exits_0() -> None:
    """A script that sends ``quit`` and waits, its end of the pipe still open: the stdin
    thread is blocked in a read as the program ends (a BufferedReader there made Python
    abort at shutdown, exit -6)."""
    ruth = subprocess.Popen([sys.executable, "-m", "ruth_engine", "live", "--headless"],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)
    assert ruth.stdin is not None and ruth.stdout is not None
    try:
        ruth.stdin.write(b"status\nquit\n")
        ruth.stdin.flush()
        code = ruth.wait(60)
        events = [json.loads(line) for line in ruth.stdout.read().decode().splitlines()]
        assert code == 0, ruth.stderr.read().decode() if ruth.stderr else ""
        assert [e["event"] for e in events if e["command"] == "quit"] == ["queued", "finished"]
    finally:
        ruth.kill()
        ruth.stdin.close()
        ruth.wait()
