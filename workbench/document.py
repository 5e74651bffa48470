"""The workbench document: markup, the current schedule and speech, the cursor (Qt-free).

Views subscribe to its events (``workbench.qt.model`` adapts them to Qt signals); the
document never knows its views. Results come from the loader as replies tagged with the id
of their request: only the reply to the latest request is taken, so a stale result never
replaces a newer one, and the previous result stays until the new one is ready.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ruth_engine.animate.track import params_at
from ruth_engine.face.params import FaceParams
from ruth_engine.markup.model import Markup
from ruth_engine.schedule.model import Schedule
from workbench.events import Event
from workbench.sampled import Sampled


@dataclass(frozen=True)
class Loaded:
    """Everything the views show for one version of the document."""

    schedule: Schedule
    samples: npt.NDArray[np.float32]  # (n_samples,) mono, -1..1
    sample_rate_hz: int
    pitch: Sampled  # F0 in Hz, NaN when unvoiced
    markup: Markup | None = None  # None for a schedule opened without its markup
    warnings: tuple[str, ...] = ()

    @property
    def duration(self) -> float:
        return max(self.schedule.duration, len(self.samples) / self.sample_rate_hz)


@dataclass(frozen=True)
class Reply:
    """The loader's answer to request ``request_id``: a result or an error message."""

    request_id: int
    loaded: Loaded | None = None
    error: str | None = None


class Document:
    def __init__(self) -> None:
        self.path: Path | None = None
        self.markup: Markup | None = None
        self.loaded: Loaded | None = None
        self.cursor = 0.0
        self.selection: tuple[float, float] | None = None
        self._issued = 0
        self._awaited: int | None = None
        self.loaded_changed: Event[Loaded] = Event()
        self.markup_changed: Event[Markup | None] = Event()
        self.cursor_changed: Event[float] = Event()
        self.selection_changed: Event[tuple[float, float] | None] = Event()
        self.busy_changed: Event[bool] = Event()
        self.status_changed: Event[str] = Event()

    # -- requests and replies ---------------------------------------------------------

    @property
    def busy(self) -> bool:
        return self._awaited is not None

    @property
    def latest_request(self) -> int | None:
        return self._awaited

    def new_request(self) -> int:
        """The id for a new request; every earlier request is stale from now on."""
        self._issued += 1
        was_busy = self.busy
        self._awaited = self._issued
        if not was_busy:
            self.busy_changed.emit(True)
        return self._issued

    def accept(self, reply: Reply) -> bool:
        """Take the reply to the latest request; drop (and return False for) any other."""
        if reply.request_id != self._awaited:
            return False
        self._awaited = None
        if reply.loaded is None:
            self.status_changed.emit(reply.error or "loading failed")
        else:
            self._show(reply.loaded)
        self.busy_changed.emit(False)  # last: whoever waits for the answer sees it in place
        return True

    def _show(self, loaded: Loaded) -> None:
        self.loaded = loaded
        if loaded.markup is not None and loaded.markup is not self.markup:
            self.markup = loaded.markup
            self.markup_changed.emit(self.markup)
        self.loaded_changed.emit(loaded)
        if self.selection is not None and self.selection[0] >= loaded.duration:
            self.set_selection(None)
        self.set_cursor(self.cursor)
        self.status_changed.emit(summary(loaded))

    def set_markup(self, markup: Markup | None, path: Path | None = None) -> None:
        self.markup = markup
        if path is not None:
            self.path = path
        self.markup_changed.emit(markup)

    # -- time -------------------------------------------------------------------------

    @property
    def duration(self) -> float:
        return self.loaded.duration if self.loaded is not None else 0.0

    def set_cursor(self, t: float) -> None:
        self.cursor = min(max(float(t), 0.0), self.duration)
        self.cursor_changed.emit(self.cursor)

    def set_selection(self, span: tuple[float, float] | None) -> None:
        if span is not None:
            a, b = sorted((min(max(s, 0.0), self.duration) for s in span))
            span = (a, b) if b > a else None
        self.selection = span
        self.selection_changed.emit(span)

    def face_at(self, t: float) -> FaceParams:
        """The face at ``t`` seconds of the current schedule; neutral before any."""
        if self.loaded is None:
            return FaceParams()
        return params_at(self.loaded.schedule, t)


def summary(loaded: Loaded) -> str:
    s = loaded.schedule
    voice = f" ({s.voice})" if s.voice else ""
    text = (f"{len(s.words)} words, {len(s.phrases)} phrases, {len(s.actions)} actions, "
            f"{loaded.duration:.2f} s of speech{voice}")
    return text + "".join(f"; warning: {w}" for w in loaded.warnings)
