"""Festival for the real-time pipeline: one child process, started on first use, shared by
the requests of one loader (the workbench's and ``ruth live``'s)."""

from __future__ import annotations

import threading
from collections.abc import Callable

from ruth_engine.markup.model import Markup
from ruth_engine.speech.festival import FestivalProcess
from ruth_engine.errors import FestivalError
from ruth_engine.speech.synthesize import PendingSpeech, Speech, start_synthesis, synthesize
from ruth_engine.speech.voices import DEFAULT_VOICE, VOICES

Synthesiser = Callable[[Markup], Speech]


class FestivalSynthesiser:
    """Festival through the engine; one child process, started on first use.

    ``festival``: a child already started with this voice's selection (the workbench
    starts one before it imports Qt, so that Festival loads while Python imports).
    """

    def __init__(self, voice: str = DEFAULT_VOICE, festival: FestivalProcess | None = None) -> None:
        self.voice = voice
        self._festival: FestivalProcess | None = festival
        self._lock = threading.Lock()
        self._early: tuple[Markup, Speech] | None = None  # what prefetch() synthesised
        self._unread: list[PendingSpeech] = []  # sent by send(), oldest first

    def prefetch(self, read: Callable[[], Markup]) -> threading.Thread:
        """Synthesise ``read()`` now, on a thread of its own, so that the first call with
        that markup gets it at once (the workbench asks for its file's speech while it
        builds its window instead of after). A failure keeps nothing: the call then
        synthesises and raises as ever."""
        def run() -> None:
            with self._lock:
                if self._unread:  # asked for already (send): its answer must not be read here
                    return
                try:
                    markup = read()
                    self._early = (markup, synthesize(markup, self.voice, self._process()))
                except Exception:  # said by the call that needs it, if one does
                    self._early = None
        thread = threading.Thread(target=run, name="ruth-festival-prefetch", daemon=True)
        thread.start()
        return thread

    def start(self) -> None:
        """Start Festival now (it loads its voice while the caller does other things)."""
        with self._lock:
            self._process()

    def _process(self) -> FestivalProcess:
        if self._festival is None:
            self._festival = FestivalProcess()
            self._festival.start(preload=VOICES[self.voice].selection_call())
        return self._festival

    def __call__(self, markup: Markup) -> Speech:
        with self._lock:
            early, self._early = self._early, None
            if early is not None and early[0] == markup:
                return early[1]
            passed, self._unread = self._unread, []
            try:
                return synthesize(markup, self.voice, self._process())
            finally:
                _discard(passed)

    def send(self, markup: Markup) -> Callable[[], Speech] | None:
        """Send the request for ``markup`` now, on the caller's thread, and return what
        waits for its answer (to be called on another thread); None where Festival is busy
        with another call (then the call does it all). A request sent and never waited for
        (a newer one replaced it) is passed over when a later one is read."""
        if not self._lock.acquire(blocking=False):
            return None
        try:
            early, self._early = self._early, None
            if early is not None and early[0] == markup:
                speech = early[1]
                return lambda: speech
            pending = start_synthesis(markup, self.voice, self._process())
            self._unread.append(pending)
        finally:
            self._lock.release()

        def wait() -> Speech:
            with self._lock:
                if pending not in self._unread:  # a later call read past it
                    raise FestivalError("the request was passed over for a newer one")
                at = self._unread.index(pending)
                passed, self._unread = self._unread[:at], self._unread[at + 1:]
                try:
                    return pending.result()  # (past the answers of those sent before it)
                finally:
                    _discard(passed)
        return wait

    def set_voice(self, voice: str) -> None:
        """Speak with ``voice`` from the next call (Festival is started again)."""
        if voice != self.voice:
            self.close()
            self._early = None
            self.voice = voice

    def close(self) -> None:
        with self._lock:
            passed, self._unread = self._unread, []
            _discard(passed)
            if self._festival is not None:
                self._festival.close()
                self._festival = None


def _discard(passed: list[PendingSpeech]) -> None:
    """The speech files of requests sent and never read (Festival has answered them)."""
    for pending in passed:
        pending.discard()
