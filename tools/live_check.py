"""The issue-11 check, as a judge runs it: ``ruth live --headless`` driven over a plain
stdin pipe (no ``LiveClient``), with markups that are not in the repository, then
``ruth eliza`` and ``ruth feedback`` piped into ``ruth live --headless``.

1. synthesize a long utterance, ``interrupt`` about a second after its ``started`` event:
   the ``interrupted`` event within 100 ms of the line written, the clock about 1 s;
   ``save`` it, ``canned`` the saved folder (the replay must last the schedule's duration),
   broken markup (an ``error`` event with its line and column, and the process goes on:
   a short utterance after it finishes), ``quit`` with stdin still open (exit 0).
2. ``printf ... | ruth eliza | ruth live --headless`` and
   ``ruth feedback --every 1 --count 4 | ruth live --headless``: every request finishes,
   no ``error``, exit 0 for all three processes.
3. the gap between consecutive utterances queued together, and command -> ``started``
   (the first frame) for ten-word utterances on kal, as this client sees them.

Prints each number beside its goal and exits 1 if a check failed:

    python tools/live_check.py [--json numbers.json] [--ruth 'python -m ruth_engine']
"""

from __future__ import annotations

import argparse
import json
import queue
import shlex
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import IO, Any

# Not in the repository: a long utterance to interrupt, a short one, ten-word ones.
LONG = ('synthesize ((every ()) (winter ((accent "H*"))) (the ()) (shepherds ((accent "L+H*") '
        '(brow "1+2"))) (drove ((accent "H*"))) (their ()) (flocks ((accent "!H*") (tone "L-"))) '
        '(down ()) (from ()) (the ()) (windy ((accent "H*"))) (uplands ((accent "!H*") '
        '(tone "L-") (brow))) (into ()) (the ()) (sheltered ((accent "H*") (jog "D*"))) '
        '(valley ((accent "!H*") (tone "L-L%"))))')
SHORT = ('synthesize ((parsnips ((accent "H*") (jog "D*"))) (taste ((accent "!H*"))) '
         '(sweeter ((accent "L+H*") (tone "L-L%") (blink))))')
BROKEN = 'synthesize ((copper ((accent "H*"))) (kettles ((accent "X*") (tone "L-L%"))))'
TEN_WORDS = [
    "the patient gardener planted twelve young apple trees along the wall",
    "my cousin repaired an ancient bicycle with parts from the market",
    "bright lanterns swayed gently above the crowded square during the festival",
]
ELIZA_LINES = ["I need a holiday by the sea", "my brother never listens to me",
               "I am tired of waiting", "bye"]
GOAL_INTERRUPT, GOAL_FIRST_FRAME = 0.100, 0.150


def ten(text: str) -> str:
    words = text.split()
    body = [f'({w} ((accent "H*")))' if i % 3 == 1 else f"({w} ())"
            for i, w in enumerate(words[:-1])]
    body.append(f'({words[-1]} ((accent "H*") (tone "L-L%")))')
    return "synthesize (" + " ".join(body) + ")"


class Live:
    """One ``ruth live --headless`` child: lines to its stdin, events read on a thread and
    stamped with this process's clock as they arrive."""

    def __init__(self, ruth: list[str]) -> None:
        self.proc = subprocess.Popen([*ruth, "live", "--headless"], stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        self.events: queue.Queue[tuple[float, dict[str, Any]]] = queue.Queue()
        self.seen: list[dict[str, Any]] = []
        self._next = 0
        self.stderr = ""
        threading.Thread(target=self._read, daemon=True).start()
        threading.Thread(target=self._read_stderr, daemon=True).start()

    def _read(self) -> None:
        assert self.proc.stdout is not None
        for raw in self.proc.stdout:
            self.events.put((time.perf_counter(), json.loads(raw)))

    def _read_stderr(self) -> None:
        assert self.proc.stderr is not None
        self.stderr = self.proc.stderr.read().decode("utf-8", "replace")

    def send(self, line: str) -> tuple[int, float]:
        """Write one line; its request id (lines are numbered in order) and when."""
        assert self.proc.stdin is not None
        self._next += 1
        sent = time.perf_counter()
        self.proc.stdin.write((line + "\n").encode())
        self.proc.stdin.flush()
        return self._next, sent

    def wait(self, rid: int, *events: str, timeout_s: float = 60.0) -> tuple[float, dict[str, Any]]:
        """The first of ``events`` for request ``rid`` (an error for it raises)."""
        for got in self.seen:
            if got["id"] == rid and got["event"] in events:
                self.seen.remove(got)
                return got["_at"], got
        end = time.monotonic() + timeout_s
        while True:
            at, event = self.events.get(timeout=max(0.01, end - time.monotonic()))
            event["_at"] = at
            if event["id"] == rid and event["event"] in events:
                return at, event
            if event["id"] == rid and event["event"] == "error" and "error" not in events:
                raise AssertionError(f"request {rid}: {event['message']}")
            self.seen.append(event)


def check(ok: bool, what: str, failures: list[str]) -> None:
    print(("  ok    " if ok else "  FAIL  ") + what)
    if not ok:
        failures.append(what)


def scenario(ruth: list[str], folder: Path, failures: list[str]) -> dict[str, Any]:
    print("1. synthesize, interrupt, save, canned, broken markup, quit (stdin pipe)")
    live = Live(ruth)
    numbers: dict[str, Any] = {}
    try:
        rid, _ = live.send(LONG)
        _, started = live.wait(rid, "started", timeout_s=120)
        check(started["duration"] > 3.0, f"long utterance started ({started['duration']:.2f} s, "
              f"{started['latency'] * 1000:.0f} ms from its line, Festival cold)", failures)
        time.sleep(1.0)
        stop, sent = live.send("interrupt")
        at, interrupted = live.wait(rid, "interrupted", timeout_s=5)
        latency = at - sent
        numbers.update(interrupt_s=latency, played_s=interrupted["played"],
                       interrupt_inside_s=interrupted["latency"])
        check(latency <= GOAL_INTERRUPT, f"interrupted {latency * 1000:.1f} ms after the line "
              f"(inside RUTH {interrupted['latency'] * 1000:.1f} ms; goal <= 100 ms)", failures)
        check(0.9 <= interrupted["played"] <= 1.2,
              f"the clock shows {interrupted['played']:.3f} s played (about 1 s)", failures)
        live.wait(stop, "finished")
        saved_dir = folder / "saved"
        rid_save, _ = live.send(f"save {shlex.quote(str(saved_dir))}")
        _, saved = live.wait(rid_save, "saved")
        check(saved["of"] == rid and sorted(saved["files"]) == ["schedule.json", "speech.wav",
                                                                 "utterance.ruth"],
              f"saved {saved['files']} of request {saved['of']}", failures)
        duration = json.loads((saved_dir / "schedule.json").read_text())["duration"]
        rid_canned, _ = live.send(f"canned {shlex.quote(str(saved_dir))}")
        _, c_started = live.wait(rid_canned, "started")
        _, c_done = live.wait(rid_canned, "finished", timeout_s=60)
        lasted = c_done["wall"] - c_started["wall"]
        numbers.update(canned_lasted_s=lasted, canned_schedule_s=duration)
        check(abs(lasted - duration) <= 0.1, f"canned replay lasted {lasted:.3f} s, the "
              f"schedule {duration:.3f} s", failures)
        rid_bad, _ = live.send(BROKEN)
        _, bad = live.wait(rid_bad, "error", "queued")
        check(bad["event"] == "error" and "X*" in bad["message"] and bad["column"] > 1,
              f"broken markup: error at {bad.get('line')}:{bad.get('column')}: "
              f"{bad.get('message', '')[:70]}...", failures)
        rid_short, _ = live.send(SHORT)
        _, after = live.wait(rid_short, "finished", timeout_s=60)
        check(after["event"] == "finished", "a short utterance after it finished (it went on)",
              failures)
        rid_quit, _ = live.send("quit")
        live.wait(rid_quit, "finished")
        code = live.proc.wait(30)  # stdin still open: quit alone ends it
        check(code == 0, f"quit: exit {code}", failures)
    finally:
        if live.proc.poll() is None:
            live.proc.kill()
        live.proc.wait()
    return numbers


def timings(ruth: list[str], failures: list[str]) -> dict[str, Any]:
    print("3. gaps between consecutive utterances, command -> first frame (10 words, kal)")
    live = Live(ruth)
    try:
        warm, _ = live.send("say Warming up.")
        live.wait(warm, "finished", timeout_s=120)
        firsts = []
        for text in TEN_WORDS * 2:
            rid, sent = live.send(ten(text))
            at, _ = live.wait(rid, "started")
            firsts.append(at - sent)
            live.wait(rid, "finished")
        ids = [live.send(ten(text))[0] for text in TEN_WORDS]
        walls = {}
        for rid in ids:
            walls[rid] = (live.wait(rid, "started")[1]["wall"],
                          live.wait(rid, "finished")[1]["wall"])
        gaps = [walls[b][0] - walls[a][1] for a, b in zip(ids, ids[1:])]
        rid_quit, _ = live.send("quit")
        live.wait(rid_quit, "finished")
        live.proc.wait(30)
    finally:
        if live.proc.poll() is None:
            live.proc.kill()
        live.proc.wait()
    median = statistics.median(firsts)
    check(median <= GOAL_FIRST_FRAME, f"command -> first frame: median {median * 1000:.0f} ms, "
          f"max {max(firsts) * 1000:.0f} ms (n={len(firsts)}; goal <= 150 ms)", failures)
    check(max(gaps) <= 0.1, f"gaps between consecutive utterances: "
          f"{[round(g * 1000, 1) for g in gaps]} ms", failures)
    return {"first_frame_s": firsts, "gaps_s": gaps}


def piped(ruth: list[str], failures: list[str]) -> dict[str, Any]:
    print("2. ruth eliza | ruth live --headless, ruth feedback | ruth live --headless")
    numbers: dict[str, Any] = {}
    for name, app, stdin in (
            ("eliza", [*ruth, "eliza", "--seed", "3"], "\n".join(ELIZA_LINES) + "\n"),
            ("feedback", [*ruth, "feedback", "--every", "1", "--count", "4", "--seed", "5"],
             None)):
        source = subprocess.Popen(app, stdin=subprocess.PIPE if stdin else subprocess.DEVNULL,
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        sink = subprocess.Popen([*ruth, "live", "--headless"], stdin=source.stdout,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        assert source.stdout is not None
        source.stdout.close()  # the pipe is the two children's now
        if stdin:
            assert source.stdin is not None
            source.stdin.write(stdin.encode())
            source.stdin.close()
        out, err = sink.communicate(timeout=180)
        source_err = source.stderr.read().decode() if source.stderr is not None else ""
        source_code = source.wait(30)
        events = [json.loads(line) for line in out.decode().splitlines()]
        queued = {e["id"] for e in events if e["event"] == "queued"}
        finished = {e["id"] for e in events if e["event"] == "finished"}
        errors = [e for e in events if e["event"] == "error"]
        starts = [e for e in events if e["event"] == "started"]
        numbers[name] = {"requests": len(queued), "finished": len(finished),
                         "errors": len(errors),
                         "latency_s": [e["latency"] for e in starts]}
        check(source_code == 0 and sink.returncode == 0 and bool(queued) and queued == finished
              and not errors,
              f"{name}: {len(queued)} requests, {len(finished)} finished, {len(errors)} errors; "
              f"exit {source_code} | {sink.returncode}", failures)
        if errors or sink.returncode:
            print(err.decode()[-2000:], source_err[-2000:], file=sys.stderr)
    return numbers


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ruth", default=f"{shlex.quote(sys.executable)} -m ruth_engine",
                        help="how to run ruth (default: this Python's ruth_engine)")
    parser.add_argument("--json", type=Path, help="write the numbers here")
    args = parser.parse_args()
    ruth = shlex.split(args.ruth)
    failures: list[str] = []
    numbers: dict[str, Any] = {}
    with tempfile.TemporaryDirectory(prefix="ruth-live-check-") as folder:
        numbers["scenario"] = scenario(ruth, Path(folder), failures)
    numbers["piped"] = piped(ruth, failures)
    numbers["timings"] = timings(ruth, failures)
    if args.json:
        args.json.write_text(json.dumps(numbers, indent=1))
    print(f"{'all checks passed' if not failures else str(len(failures)) + ' check(s) failed'}")
    return 1 if failures else 0


if __name__ == "__main__":
    raise SystemExit(main())
