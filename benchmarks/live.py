"""``ruth live --headless`` (issue 11), measured as a client sees it, each number beside a
baseline of the same run:

(a) command -> first frame for a 10-word utterance on kal (goal <= 150 ms): from writing the
    ``synthesize`` line to reading its ``started`` event (sent once the first frame is
    evaluated); baseline: the engine path alone in this process (synthesize + schedule +
    the first frame), the least any live RUTH could take, split into where its time goes:
    Festival's round trip (its synthesis and read-back, not ours to cut), the rest of
    ``synthesize`` (wave file, reply parsing), ``derive_schedule`` and the first
    ``params_at``.
(b) interrupt latency (goal <= 100 ms): from writing ``interrupt`` a second into an
    utterance to reading its ``interrupted`` event, and the clock it shows; baseline: a
    ``status`` round trip (the protocol alone).
(c) the gap between consecutive utterances (queued together): from one's ``finished`` to
    the next's ``started`` (the process's own clock); goal: no gap beyond Festival's time
    (the issue), here at most a frame (16.7 ms), as the next is prepared while one plays;
    baseline: the engine path of one utterance (what the gap would be were nothing
    prepared ahead).

    python benchmarks/live.py [--repeat 10] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

from ruth_engine.animate.track import params_at
from ruth_engine.live.client import LiveClient
from ruth_engine.markup.reader import parse_markup
from ruth_engine.schedule.derive import derive_schedule
from ruth_engine.speech.festival import FestivalProcess
from ruth_engine.speech.synthesize import synthesize
from ruth_engine.speech.voices import VOICES

TEN_WORDS = [  # ten words each, not in the repository's examples
    "the tired farmer carried seven heavy baskets across the muddy field",
    "a small orange kitten slept quietly beside the warm kitchen stove",
    "our neighbours painted their wooden fence bright yellow last summer",
    "several students waited patiently outside the library before it opened",
    "the old captain told amazing stories about storms and distant islands",
]
LONG = ("the lighthouse keeper rowed slowly across the dark harbour towards the sleeping "
        "village while gulls circled overhead")


def markup_of(text: str, final: str = "L-L%") -> str:
    words = text.split()
    entries = [f'({w} ((accent "H*")))' if i % 3 == 1 else f"({w} ())"
               for i, w in enumerate(words[:-1])]
    entries.append(f'({words[-1]} ((accent "H*") (tone "{final}")))')
    return "(" + " ".join(entries) + ")"


GOAL_FIRST_FRAME, GOAL_INTERRUPT, GOAL_GAP = 0.150, 0.100, 1 / 60


class _TimedFestival:
    """The Festival process, its round trips timed."""

    def __init__(self, festival: FestivalProcess) -> None:
        self.festival, self.last = festival, 0.0

    def request(self, call: str, timeout_s: float = 30.0) -> list[list[str]]:
        began = time.perf_counter()
        try:
            return self.festival.request(call, timeout_s)
        finally:
            self.last = time.perf_counter() - began

    def stderr_tail(self) -> str:
        return self.festival.stderr_tail()


def engine_path(festival: FestivalProcess, text: str) -> tuple[float, float, float, float, float]:
    """(total, Festival's round trip, the rest of synthesize, derive_schedule, params_at)."""
    markup = parse_markup(markup_of(text))
    timed = _TimedFestival(festival)
    began = time.perf_counter()
    speech = synthesize(markup, "kal", timed)  # type: ignore[arg-type]
    synthesised = time.perf_counter()
    schedule = derive_schedule(markup, speech.utterance, "speech.wav", voice="kal")
    derived = time.perf_counter()
    params_at(schedule, 0.0)
    done = time.perf_counter()
    return (done - began, timed.last, synthesised - began - timed.last, derived - synthesised,
            done - derived)


def first_frame(ruth: LiveClient, text: str) -> tuple[float, float]:
    sent = time.perf_counter()
    rid = ruth.send("synthesize " + markup_of(text))
    started = ruth.wait_for(rid, "started")
    took = time.perf_counter() - sent
    ruth.wait_for(rid, "finished", timeout_s=60)
    return took, float(started.get("latency"))


def interrupt(ruth: LiveClient) -> tuple[float, float, float]:
    rid = ruth.send("synthesize " + markup_of(LONG))
    ruth.wait_for(rid, "started")
    time.sleep(1.0)
    sent = time.perf_counter()
    stop = ruth.send("interrupt")
    event = ruth.wait_for(rid, "interrupted")
    took = time.perf_counter() - sent
    ruth.wait_for(stop, "finished")
    time.sleep(0.2)
    return took, float(event.get("played")), float(event.get("latency"))


def status_round_trip(ruth: LiveClient) -> float:
    sent = time.perf_counter()
    ruth.wait_for(ruth.send("status"), "finished")
    return time.perf_counter() - sent


def gaps(ruth: LiveClient) -> list[float]:
    ids = [ruth.send("synthesize " + markup_of(t)) for t in TEN_WORDS]
    starts, ends = {}, {}
    for rid in ids:
        starts[rid] = ruth.wait_for(rid, "started", timeout_s=60).wall
        ends[rid] = ruth.wait_for(rid, "finished", timeout_s=60).wall
    return [starts[b] - ends[a] for a, b in zip(ids, ids[1:])]


def ms(values: list[float], goal: float | None = None) -> str:
    text = (f"median {statistics.median(values) * 1000:.1f} ms, "
            f"max {max(values) * 1000:.1f} ms (n={len(values)})")
    if goal is None:
        return text
    verdict = "met" if statistics.median(values) <= goal else "NOT met"
    return f"{text}   goal <= {goal * 1000:.0f} ms (median): {verdict}"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=10)
    parser.add_argument("--json", help="write the numbers here")
    args = parser.parse_args()
    with FestivalProcess() as festival:
        festival.start(preload=VOICES["kal"].selection_call())
        engine_path(festival, TEN_WORDS[0])  # warm
        parts = [engine_path(festival, TEN_WORDS[i % len(TEN_WORDS)]) for i in range(args.repeat)]
    base = [p[0] for p in parts]
    with LiveClient.start() as ruth:
        ruth.wait_for(ruth.send("say Warming up."), "finished", timeout_s=60)
        frames = [first_frame(ruth, TEN_WORDS[i % len(TEN_WORDS)]) for i in range(args.repeat)]
        round_trips = [status_round_trip(ruth) for _ in range(args.repeat)]
        stops = [interrupt(ruth) for _ in range(max(3, args.repeat // 2))]
        between = gaps(ruth) + gaps(ruth)
        ruth.wait_for(ruth.send("quit"), "finished")
    client_ff = [f for f, _ in frames]
    print("(a) command -> first frame, 10 words, kal (goal <= 150 ms)")
    print(f"    live, as the client sees it: {ms(client_ff, GOAL_FIRST_FRAME)}")
    print(f"    live, inside the process:    {ms([i for _, i in frames])}")
    print(f"    baseline, engine path alone: {ms(base)}")
    for k, name in enumerate(("Festival's round trip", "rest of synthesize", "derive_schedule",
                              "first params_at"), start=1):
        print(f"      {name + ':':28s}{ms([p[k] for p in parts])}")
    print(f"    ratio (medians): {statistics.median(client_ff) / statistics.median(base):.2f}")
    print("(b) interrupt a second in -> interrupted event (goal <= 100 ms)")
    print(f"    live, as the client sees it: {ms([s[0] for s in stops], GOAL_INTERRUPT)}")
    print(f"    clock shown: {[round(s[1], 3) for s in stops]} s played")
    print(f"    baseline, status round trip: {ms(round_trips)}")
    print("(c) gap between consecutive utterances (finished -> next started)")
    print(f"    live: {ms(between, GOAL_GAP)}")
    print(f"    baseline, one utterance's engine path (the gap with nothing prepared): "
          f"{ms(base)}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as out:
            json.dump({"first_frame_s": client_ff, "engine_path_s": base,
                       "engine_parts_s": [list(p[1:]) for p in parts],
                       "interrupt_s": [s[0] for s in stops], "played_s": [s[1] for s in stops],
                       "status_s": round_trips, "gaps_s": between}, out, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
