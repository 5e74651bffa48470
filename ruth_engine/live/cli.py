"""``ruth live``: a RUTH process that other programs drive, one command a line (docs/live.md).

``--headless`` runs here, Qt-free: no window, no sound device, the system clock. Without
it the window belongs to the Qt side: this hands over to ``ruth-workbench --live`` with
the same arguments (the engine never imports Qt).
"""

from __future__ import annotations

import argparse
import os
import sys
import threading
import time
from pathlib import Path
from typing import Any

from ruth_engine.live.engine import MAX_QUEUE, LiveRuth
from ruth_engine.live.server import ListenError, Listener, parse_address, serve_stdin
from ruth_engine.speech.voices import DEFAULT_VOICE, VOICES


def add_live_arguments(p: argparse.ArgumentParser) -> None:
    """The options ``ruth live`` and ``ruth-workbench --live`` share."""
    p.add_argument("--voice", default=DEFAULT_VOICE, choices=sorted(VOICES),
                   help=f"Festival voice (default {DEFAULT_VOICE})")
    p.add_argument("--listen", metavar="HOST:PORT",
                   help="also take commands from TCP connections (loopback only, e.g. "
                   "127.0.0.1:7777, unless --allow-remote)")
    p.add_argument("--socket", metavar="PATH", type=Path,
                   help="also take commands from connections to this Unix socket")
    p.add_argument("--allow-remote", action="store_true",
                   help="let --listen take a non-loopback address; needs --token")
    p.add_argument("--token", help="a secret every connection must send first "
                   "('token SECRET'); also read from $RUTH_LIVE_TOKEN")
    p.add_argument("--max-queue", type=int, default=MAX_QUEUE, metavar="N",
                   help=f"requests that may wait at once (default {MAX_QUEUE})")


def add_window_arguments(p: argparse.ArgumentParser) -> None:
    """Options of the window only (``ruth-workbench --live``); ``--headless`` ignores them."""
    p.add_argument("--size", default="800x600", metavar="WxH",
                   help="window size (default 800x600)")
    p.add_argument("--no-sound", action="store_true",
                   help="window: no sound device, the system clock")
    p.add_argument("--screenshot", metavar="OUT.png", type=Path,
                   help="window: save it --screenshot-at seconds after start")
    p.add_argument("--screenshot-at", type=float, default=3.0, metavar="SECONDS")


def add_live_parser(commands: Any) -> None:
    p: argparse.ArgumentParser = commands.add_parser(
        "live", help="a RUTH that takes commands on stdin (and local sockets) and answers "
        "in JSON lines", description="A live RUTH: commands one per line (synthesize, say, "
        "canned, play, save, interrupt, wait, status, quit), replies as JSON lines on stdout "
        "(docs/live.md). It ends when its input ends, after what is queued.")
    p.add_argument("--headless", action="store_true",
                   help="no window and no sound device: the system clock, frames still "
                   "evaluated on schedule")
    add_live_arguments(p)
    add_window_arguments(p)
    p.set_defaults(run=run_live)


def log(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def run_live(args: argparse.Namespace) -> int:
    if not args.headless:
        return hand_over(sys.argv[sys.argv.index("live") + 1:] if "live" in sys.argv else [])
    try:
        listeners_wanted = check_listen_args(args)
    except ListenError as exc:
        log(f"ruth live: error: {exc}")
        return 2
    live = LiveRuth(voice=args.voice, max_queue=args.max_queue, log=log)
    served = start_serving(live, args)
    if served is None:
        return 2
    listeners, ended = served
    try:
        run_until_done(live, ended, stay=bool(listeners_wanted))
    except KeyboardInterrupt:
        pass
    finally:
        for listener in listeners:
            listener.close()
        live.close()
    return 0


def check_listen_args(args: argparse.Namespace) -> bool:
    token = args.token or os.environ.get("RUTH_LIVE_TOKEN")
    args.token = token
    if args.allow_remote and not token:
        raise ListenError("--allow-remote needs --token (or $RUTH_LIVE_TOKEN): remote "
                          "clients must prove they may drive this RUTH")
    if args.listen:
        parse_address(args.listen, args.allow_remote)
    return bool(args.listen or args.socket)


def start_listeners(live: LiveRuth, args: argparse.Namespace) -> list[Listener]:
    listeners = []
    if args.listen:
        host, port = parse_address(args.listen, args.allow_remote)
        listeners.append(Listener.tcp(live, host, port, args.token, log))
        log(f"ruth live: listening on {host}:{listeners[-1].address[1]}")
    if args.socket:
        listeners.append(Listener.unix(live, args.socket, args.token, log))
        log(f"ruth live: listening on {args.socket}")
    return listeners


def start_serving(live: LiveRuth, args: argparse.Namespace
                  ) -> tuple[list[Listener], threading.Event] | None:
    """The connections ``args`` asks for, and stdin, feeding ``live``; None (said on
    stderr, ``live`` closed) when a connection cannot listen."""
    try:
        listeners = start_listeners(live, args)
    except (ListenError, OSError) as exc:
        log(f"ruth live: error: cannot listen: {exc}")
        live.close()
        return None
    _, ended = serve_stdin(live)
    return listeners, ended


def run_until_done(live: LiveRuth, ended: threading.Event, stay: bool) -> None:
    """Until ``quit``, or (without listeners) until stdin ended and the queue is done."""
    while not live.quit_requested.is_set():
        if ended.is_set() and not stay and live.finish(0.05):
            return
        time.sleep(0.02)


def hand_over(argv: list[str]) -> int:
    """The window is the workbench's: ``ruth-workbench --live`` (the same arguments)."""
    command = [sys.executable, "-m", "workbench", "--live", *argv]
    sys.stdout.flush()
    os.execv(sys.executable, command)
    return 1  # not reached
