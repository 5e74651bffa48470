"""The coder's facial actions beside the rules' prediction, and the face driven as coded.

A coding (a TextGrid or EAF of the ruth-coding scheme) is the coder's record. RUTH's rules
read the markup out of the same tiers and *predict* when each action happens
(``Schedule.actions``, ruth_engine/schedule/derive.py). The coded actions themselves are
read here, verbatim (:func:`coded_actions`), and carried in the schedule beside the
prediction (``Schedule.coded``, written as ``coded_actions`` in schedule.json); nothing
here writes a coded time over a predicted one or the reverse. Two functions of the pair:

- :func:`animated` gives the schedule whose actions drive the face: ``"rule"`` the
  prediction (the paper's mode), ``"coded"`` copy synthesis from the coding: an
  underliner rises from its coded interval's start and falls back to 0 at its end (the
  ramps of the timing rules, shortened to fit), a baton peaks at its coded point, a blink
  is closed around its coded time.
- :func:`match_actions` pairs each coded action with the predicted action of the same
  channel, kind and label nearest in time: the differences are how far the rules are
  from the coder (``ruth compare``).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Literal

from ruth_engine.errors import ScheduleError
from ruth_engine.schedule.model import Action, CodedAction, Schedule
from ruth_engine.schedule.rules import Rules, default_rules
from ruth_engine.tiers.convert import BATON_SUFFIX, BLINKS, CHANNELS
from ruth_engine.tiers.model import TierSet
from ruth_engine.vocab import ACTION_CODES, BATON_MARK, ActionKind, Channel, underliner_code

AnimateMode = Literal["rule", "coded"]
ANIMATE_MODES: tuple[str, ...] = ("rule", "coded")
# Each ramp of a coded underliner takes at most this share of its interval.
MAX_RAMP_SHARE = 1.0 / 3.0


# -- reading the coding --------------------------------------------------------------------

def coded_actions(tiers: TierSet) -> tuple[CodedAction, ...]:
    """Every facial action of a coding, by the tier conventions of docs/tiers.md:
    ``brow``/``smile``/``jog`` intervals are underliners, ``*_batons`` points batons,
    ``blinks`` points blinks. Labels are kept as written, times as set; sorted by time."""
    found: list[CodedAction] = []
    for channel in CHANNELS:
        under = tiers.interval_tier(channel.value)
        if under is not None:
            found += [CodedAction(channel.value, item.label.strip(), ActionKind.UNDERLINER.value,
                                  under.name, item.start, None, item.end)
                      for item in under.items]
        batons = tiers.point_tier(channel.value + BATON_SUFFIX)
        if batons is not None:
            found += [CodedAction(channel.value, point.label.strip(), ActionKind.BATON.value,
                                  batons.name, None, point.time, None)
                      for point in batons.items]
    blinks = tiers.point_tier(BLINKS)
    if blinks is not None:
        found += [CodedAction(Channel.BLINK.value, point.label.strip() or "blink",
                              ActionKind.BLINK.value, blinks.name, None, point.time, None)
                  for point in blinks.items]
    return tuple(sorted(found, key=lambda a: (at(a), a.channel)))


def with_coding(schedule: Schedule, tiers: TierSet) -> Schedule:
    """The schedule carrying the coding's actions beside its predicted ones."""
    return replace(schedule, coded=coded_actions(tiers))


def at(action: CodedAction) -> float:
    """Where a coded action sits on the time axis: its start, else its point."""
    value = action.start if action.start is not None else action.peak
    assert value is not None, "a coded action has a start or a point"
    return value


def animatable(action: CodedAction) -> bool:
    """Whether the face can show a coded action (its label is one of its channel's codes)."""
    if action.kind == ActionKind.BLINK.value:
        return True
    return underliner_code(action.label) in ACTION_CODES.get(Channel(action.channel), ())


# -- driving the face as coded -------------------------------------------------------------

def animated(schedule: Schedule, mode: str, rules: Rules | None = None) -> Schedule:
    """The schedule whose ``actions`` drive the face: ``"rule"`` as predicted, ``"coded"``
    as coded (copy synthesis). Coded labels the face cannot show are left out."""
    if mode == "rule":
        return schedule
    if mode != "coded":
        raise ScheduleError(f"--animate {mode!r}: expected one of {', '.join(ANIMATE_MODES)}")
    if not schedule.coded:
        raise ScheduleError("the schedule carries no coded actions, so it cannot be animated "
                            "as coded; make it from a coding (ruth align --textgrid FILE, "
                            "ruth batch on coded recordings) or use --animate rule")
    rules = rules or default_rules()
    actions = [_as_action(schedule, a, rules) for a in schedule.coded if animatable(a)]
    return replace(schedule, actions=tuple(sorted(actions, key=lambda a: (a.start, a.channel))))


def _as_action(schedule: Schedule, coded: CodedAction, rules: Rules) -> Action:
    if coded.kind == ActionKind.UNDERLINER.value:
        return _underliner(schedule, coded, rules)
    if coded.kind == ActionKind.BATON.value:
        return _baton(schedule, coded, rules)
    return _blink(schedule, coded, rules)


def _underliner(schedule: Schedule, coded: CodedAction, rules: Rules) -> Action:
    assert coded.start is not None and coded.end is not None
    rule = rules.underliners[coded.channel]
    start, end = coded.start, coded.end
    longest = (end - start) * MAX_RAMP_SHARE
    first, last = _words_over(schedule, start, end)
    return Action(coded.channel, underliner_code(coded.label), coded.kind, start,
                  start + min(rule.min_attack, longest), end - min(rule.min_decay, longest),
                  end, rule.intensity, first, last, rule.shape)


def _baton(schedule: Schedule, coded: CodedAction, rules: Rules) -> Action:
    assert coded.peak is not None
    rule = rules.batons[coded.channel]
    peak = coded.peak
    word = _word_at(schedule, peak)
    return Action(coded.channel, underliner_code(coded.label) + BATON_MARK, coded.kind,
                  max(peak - rule.attack, 0.0), peak, peak,
                  min(peak + rule.decay, schedule.duration), rule.intensity, word, word,
                  rule.shape)


def _blink(schedule: Schedule, coded: CodedAction, rules: Rules) -> Action:
    assert coded.peak is not None
    rule = rules.blink
    closed_from, closed_to = coded.peak - rule.closed / 2, coded.peak + rule.closed / 2
    word = _word_at(schedule, coded.peak)
    return Action(Channel.BLINK.value, "blink", coded.kind, max(closed_from - rule.close, 0.0),
                  max(closed_from, 0.0), min(closed_to, schedule.duration),
                  min(closed_to + rule.open, schedule.duration), rule.intensity, word, word,
                  rule.shape)


def _word_at(schedule: Schedule, time: float) -> int:
    """The word holding ``time``, else the nearest (0 for a schedule without words)."""
    if not schedule.words:
        return 0
    distances = [max(w.start - time, time - w.end, 0.0) for w in schedule.words]
    return distances.index(min(distances))


def _words_over(schedule: Schedule, start: float, end: float) -> tuple[int, int]:
    over = [i for i, w in enumerate(schedule.words) if w.start < end and start < w.end]
    if not over:
        word = _word_at(schedule, 0.5 * (start + end))
        return word, word
    return over[0], over[-1]


# -- coded against predicted ---------------------------------------------------------------

@dataclass(frozen=True)
class Match:
    """A coded action and the predicted action it is compared with (None: the rules
    predict no such action near it). Deltas are coded minus predicted, in seconds; None
    where the coding has no such time (a baton has no coded onset, an underliner no
    coded peak) or nothing was predicted."""

    coded: CodedAction
    predicted: Action | None

    @property
    def onset_delta(self) -> float | None:
        if self.predicted is None or self.coded.start is None:
            return None
        return self.coded.start - self.predicted.start

    @property
    def peak_delta(self) -> float | None:
        """The coded point against the middle of the predicted peak."""
        if self.predicted is None or self.coded.peak is None:
            return None
        return self.coded.peak - peak_middle(self.predicted)

    @property
    def offset_delta(self) -> float | None:
        if self.predicted is None or self.coded.end is None:
            return None
        return self.coded.end - self.predicted.end


def peak_middle(action: Action) -> float:
    return 0.5 * (action.peak_start + action.peak_end)


def match_actions(schedule: Schedule) -> tuple[Match, ...]:
    """Each coded action of the schedule with its predicted action: the same channel, kind
    and label (a baton's without its ``*``), nearest in time, each predicted action used
    once. In the coding's order."""
    free = list(schedule.actions)
    matches = []
    for coded in schedule.coded:
        candidates = [a for a in free if _same(coded, a)]
        best = min(candidates, key=lambda a: abs(_centre(coded) - _predicted_centre(coded, a)),
                   default=None)
        if best is not None:
            free.remove(best)
        matches.append(Match(coded, best))
    return tuple(matches)


def _same(coded: CodedAction, action: Action) -> bool:
    return (action.channel == coded.channel and action.kind == coded.kind
            and underliner_code(action.label) == underliner_code(coded.label))


def _centre(coded: CodedAction) -> float:
    if coded.peak is not None:
        return coded.peak
    assert coded.start is not None and coded.end is not None
    return 0.5 * (coded.start + coded.end)


def _predicted_centre(coded: CodedAction, action: Action) -> float:
    return peak_middle(action) if coded.peak is not None else 0.5 * (action.start + action.end)


def unanimatable(schedule: Schedule) -> tuple[CodedAction, ...]:
    """The coded actions the face cannot show (their labels are no codes of RUTH's)."""
    return tuple(a for a in schedule.coded if not animatable(a))


def described(action: CodedAction) -> str:
    """One coded action in words, for messages."""
    if action.kind == ActionKind.UNDERLINER.value:
        return f"{action.tier!r} interval {action.label!r} at {action.start}..{action.end}"
    return f"{action.tier!r} point {action.label!r} at {action.peak}"
