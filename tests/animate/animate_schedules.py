"""Hand-built schedules for the animation tests (visemes and actions only)."""

from __future__ import annotations

from collections.abc import Sequence

from ruth_engine.schedule.model import Action, Schedule, Viseme


def visemes(*spans: tuple[str, float], start: float = 0.0) -> tuple[Viseme, ...]:
    """Contiguous visemes from (class, duration) pairs."""
    out: list[Viseme] = []
    t = start
    for cls, duration in spans:
        out.append(Viseme(cls, cls.lower(), t, t + duration))
        t += duration
    return tuple(out)


def action(channel: str, label: str, kind: str, start: float, peak_start: float,
           peak_end: float, end: float, intensity: float = 1.0, shape: str = "smooth") -> Action:
    return Action(channel, label, kind, start, peak_start, peak_end, end, intensity, 0, 0, shape)


def schedule(vis: Sequence[Viseme] = (), actions: Sequence[Action] = (),
             duration: float | None = None) -> Schedule:
    if duration is None:
        ends = [v.end for v in vis] + [a.end for a in actions]
        duration = max(ends, default=1.0)
    return Schedule(audio="speech.wav", duration=duration, words=(), syllables=(), phones=(),
                    tones=(), phrases=(), visemes=tuple(vis), actions=tuple(actions))
