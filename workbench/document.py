"""The workbench document: the annotation, its markup, the current schedule and speech, the
cursor (Qt-free).

The annotation is a TierSet of coding tiers (``workbench.tiers``, laid out by a corpus
template); the markup is made from it and checked as it changes (``workbench.validation``);
the speech and the schedule come from speaking that markup. Edits are commands kept on an
undo stack (``workbench.edits``). An edit that leaves valid markup the speech on screen does
not say emits ``markup_edited``: the Qt layer asks for speech again (Festival mode). Every
edit makes the request in flight stale; when the new speech comes, the tiers take its
times.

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
from ruth_engine.tiers.convert import markup_of
from ruth_engine.tiers.errors import TierError
from ruth_engine.tiers.model import TierSet
from ruth_engine.tiers.template import Template
from workbench.edits import Edit, EditError, ReplaceTiers, UndoStack
from workbench.events import Event
from workbench.sampled import Sampled
from workbench.tiers import coding_tiers, default_template
from workbench.validation import Checked, TierProblem, check_tiers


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
    def __init__(self, template: Template | None = None) -> None:
        self.path: Path | None = None
        self.markup: Markup | None = None  # of the tiers, when they read as markup
        self.template = template or default_template()
        self.tiers: TierSet | None = None
        self.problems: tuple[TierProblem, ...] = ()
        self.history = UndoStack()
        self._base: Markup | None = None  # as opened: gives the attributes no tier shows
        self._spoken: Markup | None = None  # what the speech on screen says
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
        self.tiers_changed: Event[TierSet | None] = Event()
        self.problems_changed: Event[tuple[TierProblem, ...]] = Event()
        self.markup_edited: Event[Markup] = Event()  # valid, and not what is spoken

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
        markup = loaded.markup or markup_of(loaded.schedule)
        if self._base is None:
            self._base = markup
        try:
            tiers: TierSet | None = coding_tiers(loaded.schedule, markup, self.template)
        except TierError as exc:
            tiers = None
            self.status_changed.emit(f"the speech's tiers cannot be shown: {exc}")
        # A schedule opened without its markup keeps none until the first edit makes one.
        checked = self._set_tiers(tiers, adopt=loaded.markup is not None)
        self._spoken = checked.markup if checked.valid else None
        self.loaded_changed.emit(loaded)
        if self.selection is not None and self.selection[0] >= loaded.duration:
            self.set_selection(None)
        self.set_cursor(self.cursor)
        self.status_changed.emit(summary(loaded))

    def set_markup(self, markup: Markup | None, path: Path | None = None) -> None:
        """A new annotation from ``markup`` (opened or imported; not undoable): the tiers
        follow at once when its words are those of the speech on screen, else when its
        speech comes."""
        self.markup = markup
        self._base = markup
        if path is not None:
            self.path = path
        self.history.clear()
        self.markup_changed.emit(markup)
        tiers = self._retimed(markup)
        if tiers is not None or self.tiers is not None:
            self._set_tiers(tiers)

    def _retimed(self, markup: Markup | None) -> TierSet | None:
        if markup is None or self.loaded is None:
            return None
        if [w.text for w in markup.words] != [w.text for w in self.loaded.schedule.words]:
            return None
        try:
            return coding_tiers(self.loaded.schedule, markup, self.template)
        except TierError:
            return None

    # -- the annotation -----------------------------------------------------------------

    @property
    def markup_valid(self) -> bool:
        return self.tiers is not None and self.markup is not None and not self.problems

    def edit(self, edit: Edit) -> bool:
        """Do ``edit`` (kept for undo); False, with the reason on the status, if it does
        not fit."""
        if self.tiers is None:
            self.status_changed.emit("Nothing to edit yet")
            return False
        try:
            after = self.history.push(edit, self.tiers)
        except EditError as exc:
            self.status_changed.emit(f"Cannot {edit.text}: {exc}")
            return False
        self._edited(after)
        return True

    def undo(self) -> bool:
        text = self.history.undo_text
        tiers = self.history.undo()
        if tiers is None:
            return False
        self._edited(tiers)
        self.status_changed.emit(f"Undid: {text}")
        return True

    def redo(self) -> bool:
        text = self.history.redo_text
        tiers = self.history.redo()
        if tiers is None:
            return False
        self._edited(tiers)
        self.status_changed.emit(f"Redid: {text}")
        return True

    def replace_tiers(self, tiers: TierSet, what: str = "replace the annotation") -> bool:
        """All the tiers at once, as one edit that can be undone (an import, a recovery)."""
        if self.tiers is None:
            self.set_tiers(tiers)
            return True
        return self.edit(ReplaceTiers(tiers, what))

    def set_tiers(self, tiers: TierSet, path: Path | None = None) -> None:
        """A new annotation from tiers (not undoable); its speech is asked for when valid."""
        if path is not None:
            self.path = path
        self.history.clear()
        self._base = None
        self._edited(tiers)
        self._base = self.markup

    def _edited(self, tiers: TierSet) -> None:
        self.cancel_requests()  # whatever is in flight says what the tiers no longer hold
        checked = self._set_tiers(tiers)
        if not checked.valid:
            self.status_changed.emit(f"{len(checked.problems)} problem(s) in the annotation: "
                                     "the last good speech stays")
        elif checked.markup is not None and checked.markup != self._spoken:
            self.markup_edited.emit(checked.markup)

    def _set_tiers(self, tiers: TierSet | None, adopt: bool = True) -> Checked:
        checked = Checked(None, ()) if tiers is None else \
            check_tiers(tiers, self.template, self._base)
        self.tiers, self.problems = tiers, checked.problems
        if adopt and checked.markup is not None and checked.markup != self.markup:
            self.markup = checked.markup
            self.markup_changed.emit(self.markup)
        self.tiers_changed.emit(tiers)
        self.problems_changed.emit(self.problems)
        return checked

    def cancel_requests(self) -> None:
        """Make the request in flight stale (its reply will be dropped)."""
        if self._awaited is not None:
            self._awaited = None
            self.busy_changed.emit(False)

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
