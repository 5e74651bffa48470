"""A live RUTH: the paper's command, loader, display and sound threads (Figure 2) on one
animation clock, Qt-free.

- **command**: :meth:`LiveRuth.submit` (called by whatever reads the lines: stdin, a
  socket, the live window's command line) parses a line, answers ``queued`` or ``error``
  at once, and posts the request. ``interrupt`` and ``status`` act at once; everything else
  keeps its place in the queue. :meth:`LiveRuth.play_span` is the same queue's entrance for
  a client that holds its animation already (the workbench's editing window: a span of its
  document, looping or not), with the same ids and events.
- **loader**: prepares each utterance request in order (Festival, or saved files), as soon
  as it is queued, so the next utterance is ready while the current one plays.
- **display**: takes the queue in order; plays an utterance on the clock, evaluating the
  face at 60 frames/s on schedule (with no window too: frames are published for whoever
  draws them), answers ``started`` and ``finished``; runs ``save``, ``wait`` and ``quit``
  when it reaches them.
- **sound**: the :class:`~ruth_engine.live.transport.Transport` (a
  :class:`~ruth_engine.live.output.SoundThread` when there is a device, its time heard the
  clock's source; without one, ``--headless``, the system clock). The workbench's editing
  window plays through a LiveRuth of its own too (``play_span``), so it has the same clock,
  sound thread, interrupt and stall handling.

Interrupt: the clock stops where it is (on the interrupting thread, at once), the sound
fades out over 30 ms, the face is blended back to rest over ``REST_SECONDS`` (80 ms; not
for a span whose client draws its own face, ``own_face``) and every queued
request is dropped, each with an ``interrupted`` event.
"""

from __future__ import annotations

import collections
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ruth_engine.animate.track import params_at
from ruth_engine.face.params import PARAMETER_NAMES, FaceParams
from ruth_engine.live.clock import AnimationClock
from ruth_engine.live.commands import (IMMEDIATE, MAX_LINE_BYTES, Canned, Command, CommandError,
                                       Interrupt, Play, Quit, Save, Status, Synthesize,
                                       Utterance, Wait, command_name, parse_command)
from ruth_engine.live.events import LiveEvent
from ruth_engine.live.loader import Loader, Outcome, Request
from ruth_engine.live.output import SoundThread
from ruth_engine.live.prepare import Prepared, prepare, save_prepared
from ruth_engine.live.synthesiser import FestivalSynthesiser, Synthesiser
from ruth_engine.live.transport import Transport

FPS = 60.0  # the display thread evaluates the face this often while an animation plays
MAX_QUEUE = 64  # requests waiting (utterances, save, wait, quit); more are refused
REST_SECONDS = 0.08  # an interrupted face is back at rest after this
STALL_SECONDS = 3.0  # a sound clock that stands still this long is given up for the utterance
Reply = Callable[[LiveEvent], None]
REST = np.zeros(len(PARAMETER_NAMES))  # (n_params,) FaceParams() as a row


@dataclass(frozen=True)
class PlaySpan:
    """An animation its client holds already (the workbench's document): ``start``..``end``
    seconds of it, looping with ``loop``. ``own_face``: the client draws the face at the
    clock itself (the editing window, from its cursor), so the display thread only keeps
    the clock (finished, interrupted, a stalled sound) and evaluates no frames, nor blends
    to rest on an interrupt."""

    prepared: Prepared
    start: float
    end: float
    loop: bool = False
    own_face: bool = False


@dataclass(frozen=True)
class Entry:
    """One accepted request, as the display thread sees it."""

    request_id: int
    name: str
    command: Command | PlaySpan
    reply: Reply
    received: float  # wall seconds


@dataclass(frozen=True)
class Frame:
    """The face the display thread evaluated last: what a window draws."""

    request_id: int  # 0: at rest, nothing played yet
    t: float  # the animation clock
    params: FaceParams
    index: int  # frames evaluated so far, all utterances together


class LiveRuth:
    def __init__(self, synthesiser: Synthesiser | None = None, voice: str = "kal",
                 sound: SoundThread | None = None, max_queue: int = MAX_QUEUE,
                 fps: float = FPS, log: Callable[[str], None] | None = None,
                 transport: Transport | None = None, warm_up: bool = True) -> None:
        self._t0 = time.monotonic()
        self.voice = voice
        self._synth = synthesiser if synthesiser is not None else FestivalSynthesiser(voice)
        if transport is not None and sound is not None:
            raise ValueError("give LiveRuth a sound thread or a transport, not both")
        self.transport = transport if transport is not None else Transport(sound)
        self.sound = self.transport.sound
        self.max_queue, self.fps = max_queue, fps
        self._log = log or (lambda message: None)
        self._lock = threading.Condition()
        self._queue: collections.deque[Entry] = collections.deque()
        self._ready: dict[int, Outcome[Prepared]] = {}
        self._wanted: set[int] = set()  # utterances queued and not dropped
        self._next_id = 0
        self._generation = 0  # bumped by every interrupt
        self._playing: Entry | None = None
        self._current: Entry | None = None  # taken from the queue by the display thread
        self._last: tuple[Entry, Prepared] | None = None
        self._interrupted_by: Entry | None = None
        self._interrupt_at = 0.0
        self._closing = False
        self.quit_requested = threading.Event()
        self.idle = threading.Event()
        self.idle.set()
        self._wake = threading.Event()
        self._frame = Frame(0, 0.0, FaceParams(), 0)
        self._loader: Loader[Prepared] = Loader(self._prepared, supersede=False,
                                                name="ruth-live-loader")
        if warm_up:  # Festival started now, so the first utterance does not wait for it
            self._loader.submit(Request(0, self._warm_up))
        self._display = threading.Thread(target=self._display_loop, name="ruth-display",
                                         daemon=True)
        self._display.start()

    @property
    def clock(self) -> AnimationClock:
        """The animation clock (the sound's, or the system's when there is none)."""
        return self.transport.clock

    # -- the command thread's side -------------------------------------------------------

    def wall(self) -> float:
        return time.monotonic() - self._t0

    def submit(self, line: str, reply: Reply, seq: int | None = None) -> int:
        """Take one command line; answer ``queued`` or ``error`` now. Its request id."""
        received = self.wall()
        with self._lock:
            self._next_id += 1
            request_id = self._next_id
        name = command_name(line) or "?"
        extra: tuple[tuple[str, Any], ...] = (("seq", seq),) if seq is not None else ()
        try:
            if len(line.encode("utf-8", "replace")) > MAX_LINE_BYTES:
                raise CommandError(f"line too long: more than {MAX_LINE_BYTES} bytes")
            command = parse_command(line)
        except CommandError as exc:
            reply(self._error(request_id, name, exc, extra))
            return request_id
        entry = Entry(request_id, name, command, reply, received)
        if isinstance(command, IMMEDIATE):
            reply(self._event(entry, "queued", *extra))
            self._immediate(entry)
            return request_id
        with self._lock:
            if len(self._queue) >= self.max_queue:
                refused = CommandError(f"queue full: {self.max_queue} requests are waiting; "
                                       "send 'wait' or 'interrupt'")
                reply(self._error(request_id, name, refused, extra))
                return request_id
            self._queue.append(entry)
            self.idle.clear()
            if isinstance(command, (Synthesize, Canned, Play)):
                self._wanted.add(request_id)
            warned = (("warnings", list(command.warnings)),) if (
                isinstance(command, Synthesize) and command.warnings) else ()
            reply(self._event(entry, "queued", *extra, *warned))
            self._lock.notify_all()
        if isinstance(command, (Synthesize, Canned, Play)):
            self._loader.submit(Request(request_id, self._job(request_id, command)))
        return request_id

    def play_span(self, span: PlaySpan, reply: Reply | None = None,
                  wait_s: float = 2.0) -> int:
        """Play an animation the client holds, now: what plays and what is queued is
        interrupted first, then the span takes the queue's next place, prepared already (no
        loader). Answers ``queued``, ``started``, then ``finished`` or ``interrupted``, as
        ``submit``'s requests do; returns once it has started (at most ``wait_s``), so the
        clock runs when this returns. Its request id."""
        started = threading.Event()

        def answer(event: LiveEvent) -> None:
            if event.event in ("started", "interrupted", "error"):
                started.set()
            if reply is not None:
                reply(event)

        self.interrupt()
        with self._lock:
            self._next_id += 1
            entry = Entry(self._next_id, "play", span, answer, self.wall())
            self._queue.append(entry)
            self._wanted.add(entry.request_id)
            self._ready[entry.request_id] = Outcome(entry.request_id, span.prepared)
            self.idle.clear()
            self._lock.notify_all()
        answer(self._event(entry, "queued"))
        started.wait(wait_s)
        return entry.request_id

    def refuse(self, reply: Reply, command: str, message: str, seq: int | None = None) -> int:
        """A line refused before it could be read (e.g. too long): an error with an id."""
        with self._lock:
            self._next_id += 1
            request_id = self._next_id
        extra: tuple[tuple[str, Any], ...] = (("seq", seq),) if seq is not None else ()
        reply(self._error(request_id, command, CommandError(message), extra))
        return request_id

    def _immediate(self, entry: Entry) -> None:
        if isinstance(entry.command, Interrupt):
            self.interrupt(entry)
        else:
            entry.reply(self._event(entry, "finished", *self.status().items()))

    def status(self) -> dict[str, Any]:
        with self._lock:
            playing = self._playing.request_id if self._playing else None
            taken = self._current
            current = taken.request_id if taken is not None and isinstance(
                taken.command, (Synthesize, Canned, Play, PlaySpan)) else None
            queued = len(self._queue)
        # preparing: the next request is out of the queue, waiting for the loader (Festival)
        state = ("playing" if playing is not None else "preparing" if current is not None
                 else "busy" if queued else "idle")
        return {"state": state, "playing": playing,
                "preparing": current if playing is None else None,
                "queued": queued, "frames": self._frame.index,
                "voice": self.voice, "fps": self.fps,
                "sound": self.sound.backend if self.sound is not None else "none",
                "clock": "sound" if self.transport.on_sound else "system"}

    def interrupt(self, entry: Entry | None = None) -> None:
        """Stop what plays (the display thread answers ``interrupted``), drop the queue."""
        with self._lock:
            self._generation += 1
            dropped = list(self._queue)
            self._queue.clear()
            self._wanted.clear()
            for queued in dropped:  # prepared already and never to play: let its sound go
                self._ready.pop(queued.request_id, None)
            self._interrupted_by = entry
            self._interrupt_at = self.wall()
            self._lock.notify_all()
        self.transport.interrupt()  # the clock stops here, not at the display's next frame
        self._wake.set()
        for queued in dropped:
            queued.reply(self._event(queued, "interrupted", ("dropped", True)))
        if entry is not None:
            entry.reply(self._event(entry, "finished", ("dropped", len(dropped))))
        self._update_idle()

    def latest_frame(self) -> Frame:
        return self._frame

    def finish(self, timeout_s: float | None = None) -> bool:
        """Wait until everything queued has been done (input ended). Whether it was."""
        return self.idle.wait(timeout_s)

    def close(self) -> None:
        with self._lock:
            self._closing = True
            self._generation += 1
            self._lock.notify_all()
        self._wake.set()
        self._display.join(2.0)
        self._loader.close(2.0)
        closer = getattr(self._synth, "close", None)
        if callable(closer):
            closer()
        self.transport.close()

    # -- the loader's side ---------------------------------------------------------------

    def _warm_up(self) -> Prepared:
        starter = getattr(self._synth, "start", None)
        if callable(starter):
            try:
                starter()
            except Exception as exc:  # reported once the first utterance needs Festival
                self._log(f"ruth live: Festival did not start: {exc}")
        raise _WarmUp()

    def _job(self, request_id: int, utterance: Utterance) -> Callable[[], Prepared]:
        def job() -> Prepared:
            with self._lock:
                if request_id not in self._wanted:
                    raise _Dropped()
            return prepare(utterance, self._synth)
        return job

    def _prepared(self, outcome: Outcome[Prepared]) -> None:
        if outcome.request_id == 0:
            return
        with self._lock:
            if outcome.request_id in self._wanted:  # else dropped by an interrupt
                self._ready[outcome.request_id] = outcome
                self._lock.notify_all()

    # -- the display thread --------------------------------------------------------------

    def _display_loop(self) -> None:
        while (entry := self._next_entry()) is not None:
            try:
                self._run(entry)
            except Exception as exc:  # never let one request stop the display thread
                entry.reply(self._error(entry.request_id, entry.name, exc))
            with self._lock:
                self._playing = self._current = None
            self._update_idle()

    def _next_entry(self) -> Entry | None:
        with self._lock:
            while not self._queue and not self._closing:
                self._lock.wait()
            if self._closing:
                return None
            self._current = self._queue.popleft()
            return self._current

    def _update_idle(self) -> None:
        with self._lock:
            if not self._queue and self._playing is None:
                self.idle.set()

    def _run(self, entry: Entry) -> None:
        command = entry.command
        if isinstance(command, (Synthesize, Canned, Play, PlaySpan)):
            generation = self._generation
            outcome = self._await(entry.request_id, generation)
            if outcome is None:  # interrupted while it was being prepared
                entry.reply(self._event(entry, "interrupted", ("dropped", True)))
                return
            if outcome.value is None:
                entry.reply(self._error(entry.request_id, entry.name,
                                        RuntimeError(outcome.error or "not prepared")))
                return
            self._play(entry, outcome.value, generation)
        elif isinstance(command, Save):
            self._save(entry, command.folder)
        elif isinstance(command, Quit):
            entry.reply(self._event(entry, "finished"))
            self.quit_requested.set()
        else:
            assert isinstance(command, Wait)
            entry.reply(self._event(entry, "finished"))

    def _await(self, request_id: int, generation: int) -> Outcome[Prepared] | None:
        with self._lock:
            self._playing = None
            while request_id not in self._ready:
                if self._generation != generation:
                    return None
                self._lock.wait(0.05)
            return self._ready.pop(request_id)

    def _play(self, entry: Entry, prepared: Prepared, generation: int) -> None:
        with self._lock:
            if self._generation != generation:
                entry.reply(self._event(entry, "interrupted", ("dropped", True)))
                return
            self._playing = entry
            self._wanted.discard(entry.request_id)
        span = entry.command if isinstance(entry.command, PlaySpan) else None
        start, end, loop = ((span.start, span.end, span.loop) if span is not None
                            else (0.0, max(prepared.duration, 1e-3), False))
        self.transport.play(prepared.samples, prepared.sample_rate_hz, start, end, loop)
        self._last = (entry, prepared)
        own_face = span is not None and span.own_face
        if not own_face:
            self._show(entry.request_id, prepared, start)  # at 0 s: evaluated by the loader
        entry.reply(self._event(entry, "started", ("duration", round(end - start, 4)),
                                ("latency", round(self.wall() - entry.received, 4)),
                                *((("warnings", list(prepared.warnings)),)
                                  if prepared.warnings else ())))
        self._run_frames(entry, prepared, generation, own_face)

    def _run_frames(self, entry: Entry, prepared: Prepared, generation: int,
                    own_face: bool = False) -> None:
        frames, slot = (0 if own_face else 1), 1
        period = 1.0 / self.fps
        began = moved_at = time.monotonic()
        last_t, stalled = self.clock.now(), False
        while True:  # frame k due at began + k / fps; late ones are skipped, not made up
            delay = began + slot * period - time.monotonic()
            if delay < -period:
                slot += int(-delay / period)
                delay = 0.0
            slot += 1
            self._wake.wait(max(0.0, delay))
            self._wake.clear()
            if self._generation != generation:
                self._stop(entry, prepared)
                return
            t = self.clock.now()
            if t != last_t:  # moving (a loop wraps back: still moving)
                last_t, moved_at = t, time.monotonic()
            elif (self.sound is not None and not stalled
                  and time.monotonic() - moved_at > STALL_SECONDS):
                stalled = True  # the device takes no sound: never hang, go on by the system clock
                self._log(f"ruth live: the sound device ({self.sound.backend}) played nothing "
                          f"for {STALL_SECONDS} s; request {entry.request_id} goes on by the "
                          "system clock")
                self.transport.use_system_clock()
            if not own_face:
                self._show(entry.request_id, prepared, t)
                frames += 1
            if not self.clock.playing:
                if self._generation != generation:  # stopped by an interrupt just now
                    self._stop(entry, prepared)
                    return
                break
        entry.reply(self._event(entry, "finished", ("frames", frames),
                                *((("clock", "system: the sound stalled"),) if stalled else ())))
        self.transport.use_sound_clock()  # the next utterance tries the sound again

    def _show(self, request_id: int, prepared: Prepared, t: float) -> None:
        params = prepared.first_frame if t <= 0.0 else params_at(prepared.schedule,
                                                                  min(t, prepared.duration))
        self._frame = Frame(request_id, t, params, self._frame.index + 1)

    def _stop(self, entry: Entry, prepared: Prepared) -> None:
        """Interrupted: clock and sound stop now, the face goes back to rest smoothly."""
        # interrupt() stopped the clock already; close() did not
        t = self.transport.interrupt() if self.clock.playing else self.clock.now()
        by = self._interrupted_by
        latency = self.wall() - self._interrupt_at
        rest = not (isinstance(entry.command, PlaySpan) and entry.command.own_face)
        entry.reply(self._event(entry, "interrupted", ("played", round(t, 4)),
                                ("latency", round(latency, 4)),
                                ("rest_in", REST_SECONDS if rest else 0.0),
                                ("by", by.request_id if by is not None else None)))
        if not rest:
            self._set_frame(0, t, REST)
            return
        start = np.array([getattr(self._frame.params, n) for n in PARAMETER_NAMES])
        began = time.monotonic()
        while (w := (time.monotonic() - began) / REST_SECONDS) < 1.0:
            blend = w * w * (3.0 - 2.0 * w)  # smoothstep: no jerk at either end
            self._set_frame(entry.request_id, t, start * (1.0 - blend) + REST * blend)
            time.sleep(1.0 / self.fps)
        self._set_frame(0, t, REST)

    def _set_frame(self, request_id: int, t: float, row: np.ndarray[Any, Any]) -> None:
        params = FaceParams(**{n: float(v) for n, v in zip(PARAMETER_NAMES, row)})
        self._frame = Frame(request_id, t, params, self._frame.index + 1)

    def _save(self, entry: Entry, folder: Path) -> None:
        if self._last is None:
            entry.reply(self._error(entry.request_id, entry.name,
                                    CommandError("nothing to save: no animation has been "
                                                 "played yet")))
            return
        source, prepared = self._last
        try:
            names = save_prepared(prepared, folder)
        except OSError as exc:
            entry.reply(self._error(entry.request_id, entry.name, exc))
            return
        entry.reply(self._event(entry, "saved", ("dir", str(folder)), ("files", names),
                                ("of", source.request_id)))

    # -- events --------------------------------------------------------------------------

    def _event(self, entry: Entry, event: str, *fields: tuple[str, Any]) -> LiveEvent:
        return LiveEvent(entry.request_id, entry.name, event, self.clock.now(), self.wall(),
                         tuple(fields))

    def _error(self, request_id: int, name: str, exc: Exception,
               extra: tuple[tuple[str, Any], ...] = ()) -> LiveEvent:
        fields: list[tuple[str, Any]] = list(extra)
        if isinstance(exc, CommandError):
            fields += [("message", exc.message), ("line", exc.line), ("column", exc.column)]
            if exc.problems:
                fields.append(("problems", [str(p) for p in exc.problems]))
        else:
            fields.append(("message", f"{type(exc).__name__}: {exc}"
                           if not isinstance(exc, RuntimeError) else str(exc)))
        self._log(f"ruth live: request {request_id} ({name}): {dict(fields)['message']}")
        return LiveEvent(request_id, name, "error", self.clock.now(), self.wall(),
                         tuple(fields))


class _WarmUp(Exception):
    """The loader's first job only starts Festival; it has nothing to play."""


class _Dropped(Exception):
    """An utterance dropped by an interrupt before the loader reached it."""
