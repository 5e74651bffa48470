"""``ruth eliza`` and ``ruth feedback``: the paper's two applications, whose output is piped
into a RUTH running in parallel (``ruth eliza | ruth live``), or sent through the Python
client (``--connect HOST:PORT|SOCKET``, or ``--start``: a headless RUTH of their own)."""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, TextIO

from ruth_engine.live.client import LiveClient

GREETING = "Hello. I am Eliza. What is on your mind?"


class Sender:
    """Commands to stdout (for a pipe), or through a client, each also shown on stderr."""

    def __init__(self, args: argparse.Namespace, name: str) -> None:
        self.name = name
        self.client: LiveClient | None = None
        if args.connect:
            self.client = LiveClient.connect(args.connect, token=args.token)
        elif args.start:
            self.client = LiveClient.start(stderr=None)
        self.wait = bool(args.start or args.connect)

    def send(self, command: str) -> None:
        print(f"{self.name}: {command}", file=sys.stderr, flush=True)
        if self.client is None:
            try:
                print(command, flush=True)
            except BrokenPipeError:
                raise SystemExit(0)
            return
        request = self.client.send(command)
        if self.wait:
            self.client.wait_for(request, timeout_s=120)

    def close(self) -> int:
        if self.client is None:
            return 0
        code = self.client.close()
        return 0 if code in (0, None) else 1


def _client_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--connect", metavar="ADDRESS",
                   help="send to a live RUTH at HOST:PORT or a Unix socket, not to stdout")
    p.add_argument("--token", help="the token that live RUTH wants (--allow-remote)")
    p.add_argument("--start", action="store_true",
                   help="start a headless live RUTH of its own and send to it")


def add_application_parsers(commands: Any) -> None:
    p: argparse.ArgumentParser = commands.add_parser(
        "eliza", help="Weizenbaum's Eliza speaking through RUTH (ruth eliza | ruth live)",
        description="Eliza: reads your lines on stdin and writes a 'synthesize' command for "
        "each response to stdout (and stderr). 'bye' ends it.")
    p.add_argument("--seed", type=int, help="choose among templates reproducibly")
    _client_options(p)
    p.set_defaults(run=run_eliza)
    p = commands.add_parser(
        "feedback", help="the feedback demo: acknowledgement sounds with randomised actions "
        "(ruth feedback | ruth live)",
        description="Every few seconds, a 'play' command with an acknowledgement sound and a "
        "new timing file: blinks, the mouth for the sound, perhaps a jog, perhaps a brow.")
    p.add_argument("--every", type=float, default=3.0, metavar="SECONDS",
                   help="seconds between acknowledgements (default 3)")
    p.add_argument("--count", type=int, default=0, metavar="N",
                   help="how many (default 0: until interrupted)")
    p.add_argument("--seed", type=int, help="random choices made reproducibly")
    p.add_argument("--out", type=Path, metavar="DIR",
                   help="where the timing files go (default: a new temporary folder, kept)")
    _client_options(p)
    p.set_defaults(run=run_feedback)


def run_eliza(args: argparse.Namespace, stdin: TextIO | None = None) -> int:
    from ruth_engine.apps.eliza import Eliza, command_for, realise, Template

    eliza = Eliza(args.seed)
    sender = Sender(args, "eliza")
    try:
        print(f"ELIZA: {GREETING}", file=sys.stderr, flush=True)
        sender.send(command_for(realise(Template(GREETING, jog="D*"), "")))
        for line in stdin or sys.stdin:
            if not line.strip():
                continue
            response = eliza.respond(line)
            print("ELIZA: " + " ".join(w.text for w in response.words), file=sys.stderr,
                  flush=True)
            sender.send(command_for(response))
            if eliza.finished(line):
                break
    except KeyboardInterrupt:
        pass
    return sender.close()


def run_feedback(args: argparse.Namespace) -> int:
    import random

    from ruth_engine.apps.acknowledgements import load_acknowledgements
    from ruth_engine.apps.feedback import next_command

    out = args.out or Path(tempfile.mkdtemp(prefix="ruth-feedback-"))
    out.mkdir(parents=True, exist_ok=True)
    print(f"feedback: timing files in {out}", file=sys.stderr, flush=True)
    rng = random.Random(args.seed)
    sounds = load_acknowledgements()
    sender = Sender(args, "feedback")
    index = 0
    try:
        while args.count <= 0 or index < args.count:
            if index:
                time.sleep(args.every)
            command, _ = next_command(rng, sounds, out, index)
            sender.send(command)
            index += 1
    except KeyboardInterrupt:
        pass
    return sender.close()
