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

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ruth_engine.animate.track import params_at
from ruth_engine.face.params import FaceParams
from ruth_engine.errors import ScheduleError
from ruth_engine.markup.model import Markup
from ruth_engine.schedule.coded import ANIMATE_MODES, Match, animated, match_actions, with_coding
from ruth_engine.schedule.model import Schedule
from ruth_engine.tiers.convert import markup_of
from ruth_engine.tiers.errors import TierError
from ruth_engine.tiers.model import TierSet
from ruth_engine.tiers.template import Template
from workbench.edits import Edit, EditError, ReplaceTiers, UndoStack
from workbench.events import Event
from workbench.sampled import Sampled
from workbench.tiers import coding_tiers, default_template, follow_speech, restore_coded
from workbench.validation import Checked, TierProblem, check_tiers, fit_warnings


@dataclass(frozen=True)
class Loaded:
    """Everything the views show for one version of the document."""

    schedule: Schedule
    samples: npt.NDArray[np.float32]  # (n_samples,) mono, -1..1
    sample_rate_hz: int
    pitch: Sampled  # F0 in Hz, NaN when unvoiced
    markup: Markup | None = None  # None for a schedule opened without its markup
    warnings: tuple[str, ...] = ()
    # True: ``pitch`` is empty and the view tracks the pitch itself, off the GUI thread
    # (synthesised speech is new on every edit: its track must not hold up the face).
    pitch_deferred: bool = False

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
        self.problems: tuple[TierProblem, ...] = ()  # the tiers' and the speech's
        self._checked_problems: tuple[TierProblem, ...] = ()
        self.history = UndoStack()
        self._base: Markup | None = None  # as opened: gives the attributes no tier shows
        self._spoken: Markup | None = None  # what the speech on screen says
        self.loaded: Loaded | None = None
        self.cursor = 0.0
        self._place_at: float | None = None  # see place_when_loaded
        self.selection: tuple[float, float] | None = None
        self._issued = 0
        self._awaited: int | None = None
        # The coder's times: while ``keep_times`` holds (recording mode) the tiers' times are
        # the record (``coded``), and speech arriving never retimes them; its schedule is the
        # prediction only. In Festival mode the tiers follow the speech, and the recording's
        # coded tiers wait in ``_coded_aside`` until recording mode comes back.
        self.keep_times = False
        self.coded = False
        self._fill_derived = False  # a coding just opened: its phones/breaks from its speech
        self._breaks_follow: bool | None = True  # None: not known until the first speech
        self._coded_aside: TierSet | None = None
        self.speech_problems: tuple[TierProblem, ...] = ()  # what the speech source refused
        # The face driven by rule (the prediction, the paper's mode) or as coded (copy
        # synthesis from the tiers); the prediction is never written over the coding.
        self.animate = "rule"
        self.animate_changed: Event[str] = Event()
        self._with_coding: tuple[object, object, Schedule] | None = None
        # the last face_at: (coded schedule it came from, animate, t, face)
        self._face: tuple[Schedule | None, str, float, FaceParams] | None = None
        self.times_changed: Event[str] = Event()  # what the tiers' times are (shown)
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
            self._refused(reply.error or "loading failed")
        else:
            self._show(reply.loaded)
        self.busy_changed.emit(False)  # last: whoever waits for the answer sees it in place
        return True

    def _refused(self, error: str) -> None:
        """The speech source refused the annotation (an aligner that cannot fit a word, a
        Festival failure): the edit is kept, and the refusal is a problem on the words tier,
        listed with the others, until speech of a later version comes."""
        self.status_changed.emit(error)
        if self.tiers is None:
            return
        span = self._changed_words() or (self.tiers.xmin, self.tiers.xmax)
        self.speech_problems = (TierProblem("words", span[0], span[1],
                                            f"the speech source refuses this: {error}"),)
        self._publish_problems()

    def _changed_words(self) -> tuple[float, float] | None:
        """The span of the words that differ from the speech on screen, if any."""
        words = self.tiers.interval_tier("words") if self.tiers is not None else None
        if words is None or self.loaded is None:
            return None
        spoken = [w.text for w in self.loaded.schedule.words]
        if len(spoken) != len(words.items):
            return None
        differ = [w for w, text in zip(words.items, spoken) if w.label != text]
        return (differ[0].start, differ[-1].end) if differ else None

    def _publish_problems(self) -> None:
        self.problems = self._checked_problems + self.speech_problems
        self.problems_changed.emit(self.problems)

    def _show(self, loaded: Loaded) -> None:
        self.loaded = loaded
        if self._place_at is not None:  # before any view hears of the speech (below)
            self.cursor = min(max(self._place_at, 0.0), loaded.duration)
            self._place_at = None
        if self.animate == "rule":
            # By rule the face at the cursor is the new speech's alone: the viewport hears
            # of it now and asks for it before the tiers are retimed and checked (as
            # set_animate says the face at the cursor is driven anew).
            self.set_cursor(self.cursor)
        # The words the recording did not fit, where the coder chose to go on with them.
        self.speech_problems = fit_warnings(loaded.schedule)
        markup = loaded.markup or markup_of(loaded.schedule)
        if self._base is None:
            self._base = markup
        if self.keep_times and self.coded and self.tiers is not None:
            # The coder's times stay; the speech gives the prediction behind the rows.
            self._spoken = markup if loaded.markup is not None else None
            if self._fill_derived:
                self._fill_derived = False
                self._add_derived(loaded, markup)
            self._follow_breaks(loaded, markup)
            self._publish_problems()
            self.loaded_changed.emit(loaded)
            self._placed(loaded)
            return
        try:
            spoken: TierSet | None = coding_tiers(loaded.schedule, markup, self.template)
        except TierError as exc:
            spoken = None
            self.status_changed.emit(f"the speech's tiers cannot be shown: {exc}")
        tiers = follow_speech(self.tiers, spoken) if spoken is not None else None
        # A schedule opened without its markup keeps none until the first edit makes one.
        checked = self._set_tiers(tiers, adopt=loaded.markup is not None)
        self._spoken = checked.markup if checked.valid else None
        if self.keep_times and tiers is not None:
            self.coded = True  # the first alignment of a recording: the coding's times
            self._breaks_follow = True
            self.times_changed.emit(self.times)
        self.loaded_changed.emit(loaded)
        self._placed(loaded)

    def _add_derived(self, loaded: Loaded, markup: Markup) -> None:
        """A coding opened without phones (or breaks) gets them from its first speech, where
        the template has them: they follow from the rest, and no coded time moves."""
        assert self.tiers is not None
        missing = [s.name for s in self.template.tiers
                   if s.name in ("phones", "breaks") and self.tiers.get(s.name) is None]
        if not missing:
            return
        try:
            spoken = coding_tiers(loaded.schedule, markup, self.template)
        except TierError:
            return
        tiers = self.tiers
        for name in missing:
            tier = spoken.get(name)
            if tier is None:
                continue
            after = "words" if name == "phones" else "tones"
            at = tiers.names.index(after) + 1 if after in tiers.names else len(tiers.tiers)
            tiers = replace(tiers, tiers=tiers.tiers[:at] + (tier,) + tiers.tiers[at:],
                            xmax=max(tiers.xmax, spoken.xmax))
        self._set_tiers(tiers)

    def _follow_breaks(self, loaded: Loaded, markup: Markup) -> None:
        """The read-only ``breaks`` tier follows the tones (its times the coded word ends)
        when it came from the speech; a coder's own breaks (an imported 4p, 3-) stay. A
        coding opened again shows which: breaks that are the rules' follow them."""
        tiers = self.tiers
        current = tiers.get("breaks") if tiers is not None else None
        if current is None or self._breaks_follow is False:
            return
        try:
            spoken = coding_tiers(loaded.schedule, markup, self.template).get("breaks")
        except TierError:
            return
        if spoken is None:
            return
        if self._breaks_follow is None:
            self._breaks_follow = spoken == current
        elif spoken != current and tiers is not None:
            self._set_tiers(tiers.with_tier(spoken))

    def _placed(self, loaded: Loaded) -> None:
        if self.selection is not None and self.selection[0] >= loaded.duration:
            self.set_selection(None)
        self.set_cursor(self.cursor)
        self.status_changed.emit(summary(loaded))

    # -- whose times ----------------------------------------------------------------------

    @property
    def times(self) -> str:
        """What the tiers' times are, as the window says it."""
        if self.keep_times and self.coded:
            return "coded times (the recording's, kept as set)"
        if self.keep_times:
            return "times from aligning the recording (waiting)"
        if self._coded_aside is not None:
            return ("times of Festival's synthesised speech; the coding's own times are kept "
                    "(saved, exported, back in recording mode)")
        return "times of Festival's synthesised speech (not a recording's)"

    def set_keep_times(self, keep: bool) -> None:
        """Recording mode (True) or Festival mode (False) from now on. Leaving recording
        mode sets the coded tiers aside; coming back takes them again (with the labels
        edited meanwhile), never the synthetic times."""
        if keep == self.keep_times:
            return
        self.keep_times = keep
        if not keep:
            if self.coded and self.tiers is not None:
                self._coded_aside = self.tiers
            self.coded = False
        elif self._coded_aside is not None:
            restored = restore_coded(self.tiers, self._coded_aside) \
                if self.tiers is not None else self._coded_aside
            self._coded_aside = None
            if restored is not None:
                self.coded = True
                self._set_tiers(restored)
        self.times_changed.emit(self.times)

    def set_coded_tiers(self, tiers: TierSet, path: Path | None = None,
                        base: Markup | None = None) -> None:
        """A new annotation whose times are the coder's (a .ruthwb, an import with times):
        kept as they are from now on, in recording mode (in Festival mode set aside for
        the recording); not undoable."""
        if path is not None:
            self.path = path
        self.history.clear()
        self._base = base
        self.coded = self.keep_times
        self._fill_derived = True
        self._breaks_follow = None if tiers.get("breaks") is not None else True
        self._coded_aside = None if self.keep_times else tiers
        self._edited(tiers)
        self._base = base or self.markup
        self.times_changed.emit(self.times)

    def record_tiers(self) -> tuple[TierSet | None, bool]:
        """The tiers to save, and whether their times are coded: in Festival mode, the
        recording's coded tiers (set aside) with the labels edited since."""
        if self.tiers is not None and self._coded_aside is not None and not self.keep_times:
            return restore_coded(self.tiers, self._coded_aside) or self._coded_aside, True
        return self.tiers, self.coded

    def set_markup(self, markup: Markup | None, path: Path | None = None) -> None:
        """A new annotation from ``markup`` (opened or imported; not undoable): the tiers
        follow at once when its words are those of the speech on screen, else when its
        speech comes."""
        self.markup = markup
        self._base = markup
        if path is not None:
            self.path = path
        self.history.clear()
        self.coded, self._coded_aside = False, None  # its times come from its speech
        self.times_changed.emit(self.times)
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
        return self.tiers is not None and self.markup is not None and \
            not any(not p.is_note for p in self.problems)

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

    def set_template(self, template: Template) -> None:
        """Another template (a tier's vocabulary chosen anew): the tiers checked again
        against it, every problem and note listed anew; no time or label moves."""
        self.template = template
        if self.tiers is not None:
            self._set_tiers(self.tiers)

    def set_tiers(self, tiers: TierSet, path: Path | None = None,
                  base: Markup | None = None) -> None:
        """A new annotation from tiers (not undoable); its speech is asked for when valid.
        ``base``: the markup the attributes no tier shows come from."""
        if path is not None:
            self.path = path
        self.history.clear()
        self.coded, self._coded_aside = False, None
        self.times_changed.emit(self.times)
        self._base = base
        self._edited(tiers)
        self._base = base or self.markup

    def _edited(self, tiers: TierSet) -> None:
        self.cancel_requests()  # whatever is in flight says what the tiers no longer hold
        self.speech_problems = ()  # said of an earlier version; asked again below
        checked, markup_changed = self._take_tiers(tiers)
        # The speech is asked for before the views hear of the edit: Festival works while
        # the rows are drawn again (the request does not wait for the drawing).
        if checked.valid and checked.markup is not None and \
                (checked.markup != self._spoken or self.coded):
            # (coded times moved with the markup the same: the prediction is timed anew)
            self.markup_edited.emit(checked.markup)
        self._announce_tiers(markup_changed)
        if not checked.valid:
            count = sum(not p.is_note for p in checked.problems)
            self.status_changed.emit(f"{count} problem(s) in the annotation: "
                                     "the last good speech stays")

    def _set_tiers(self, tiers: TierSet | None, adopt: bool = True) -> Checked:
        checked, markup_changed = self._take_tiers(tiers, adopt)
        self._announce_tiers(markup_changed)
        return checked

    def _take_tiers(self, tiers: TierSet | None, adopt: bool = True) -> tuple[Checked, bool]:
        """The document's state from ``tiers`` (checked), no view told yet; and whether the
        markup changed."""
        checked = Checked(None, ()) if tiers is None else \
            check_tiers(tiers, self.template, self._base)
        self.tiers, self._checked_problems = tiers, checked.problems
        self.problems = self._checked_problems + self.speech_problems  # before the views hear
        markup_changed = adopt and checked.markup is not None and checked.markup != self.markup
        if markup_changed:
            self.markup = checked.markup
        return checked, markup_changed

    def _announce_tiers(self, markup_changed: bool) -> None:
        """Tell the views of the tiers (and the markup) as they are now."""
        if markup_changed:
            self.markup_changed.emit(self.markup)
        self.tiers_changed.emit(self.tiers)
        self._publish_problems()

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

    def place_when_loaded(self, t: float) -> None:
        """Put the cursor at ``t`` seconds when the next speech is shown, before any view
        hears of it (``ruth-workbench --at``): the first face drawn is the one there, not
        one at 0 s and then this one."""
        self._place_at = float(t)

    def set_selection(self, span: tuple[float, float] | None) -> None:
        if span is not None:
            a, b = sorted((min(max(s, 0.0), self.duration) for s in span))
            span = (a, b) if b > a else None
        self.selection = span
        self.selection_changed.emit(span)

    def face_at(self, t: float) -> FaceParams:
        """The face at ``t`` seconds of the current schedule, by rule or as coded; neutral
        before any. The last face is kept: the viewport and the face table ask for the same
        one (on a new result and on the cursor placed after it), it is evaluated once."""
        # By rule the face is the speech's schedule's alone (the coding's actions ride
        # along unused): an edit of the tiers in Festival mode, whose speech has not come
        # yet, moves no face and costs none.
        schedule = self.coded_schedule() if self.animate != "rule" or self.loaded is None \
            else self.loaded.schedule
        last = self._face
        if last is not None and last[0] is schedule and last[1] == self.animate and last[2] == t:
            return last[3]
        driven = schedule if self.animate == "rule" else self.driven_schedule()
        face = FaceParams() if driven is None else params_at(driven, t)
        self._face = (schedule, self.animate, t, face)
        return face

    # -- coded against predicted ------------------------------------------------------------

    def set_animate(self, mode: str) -> None:
        """Drive the face ``"rule"`` (as predicted) or ``"coded"`` (as the tiers say)."""
        if mode not in ANIMATE_MODES:
            raise ValueError(f"animate {mode!r}: expected one of {', '.join(ANIMATE_MODES)}")
        if mode != self.animate:
            self.animate = mode
            self.animate_changed.emit(mode)
            self.cursor_changed.emit(self.cursor)  # the face at the cursor, driven anew

    def coded_schedule(self) -> Schedule | None:
        """The schedule on screen (its actions the prediction) carrying the coder's actions
        read from the tiers as they are now."""
        loaded, tiers = self.loaded, self.tiers
        if loaded is None:
            return None
        if tiers is None:
            return loaded.schedule
        cached = self._with_coding
        if cached is None or cached[0] is not loaded or cached[1] is not tiers:
            cached = (loaded, tiers, with_coding(loaded.schedule, tiers))
            self._with_coding = cached
        return cached[2]

    def driven_schedule(self) -> Schedule | None:
        """The schedule whose actions drive the face: by rule or as coded."""
        schedule = self.coded_schedule()
        if schedule is None or self.animate == "rule":
            return schedule
        try:
            return animated(schedule, "coded")
        except ScheduleError:  # nothing coded: as coded, the face does nothing
            return replace(schedule, actions=())

    def comparison(self) -> tuple[Match, ...]:
        """Each coded action with the predicted action it is compared with."""
        schedule = self.coded_schedule()
        return match_actions(schedule) if schedule is not None else ()


def summary(loaded: Loaded) -> str:
    s = loaded.schedule
    voice = f" ({s.voice})" if s.voice else ""
    text = (f"{len(s.words)} words, {len(s.phrases)} phrases, {len(s.actions)} actions, "
            f"{loaded.duration:.2f} s of speech{voice}")
    return text + "".join(f"; warning: {w}" for w in loaded.warnings)
