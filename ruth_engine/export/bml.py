"""Schedule -> BML 1.0: one ``speech`` with a sync point before every word, and a behaviour
per facial action, each of its sync attributes tied to a speech sync point with an offset.

Namespace ``http://www.bml-initiative.org/bml/bml-1.0``. The markup attributes of each word
(accent, tone, register, ...) ride on its ``sync`` as attributes of RUTH's own namespace, and
every behaviour carries its RUTH code (``ruth:code``), so ``ruth import-bml`` reads back what
it wrote; a realizer ignores attributes of a namespace it does not know (BML 1.0, section 7).
Tables: ``BROW_LEXEMES``, ``JOG_LEXEMES``, the sync attributes in ``SYNC_ATTRIBUTES``.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from types import MappingProxyType
from xml.sax.saxutils import quoteattr, escape

from ruth_engine.schedule.model import Action, Schedule
from ruth_engine.vocab import BATON_MARK

BML_NS = "http://www.bml-initiative.org/bml/bml-1.0"
RUTH_NS = "urn:ruth-workbench:bml:1"
SPEECH_ID = "s1"
XML_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_.-]*")

# RUTH (channel, code without "*") -> BML behaviour element and its attributes.
FACE_BEHAVIOURS: Mapping[tuple[str, str], tuple[str, tuple[tuple[str, str], ...]]] = MappingProxyType({
    ("brow", "1+2"): ("faceLexeme", (("lexeme", "RAISE_BROWS"),)),
    ("brow", "4"): ("faceLexeme", (("lexeme", "LOWER_BROWS"),)),
    ("smile", "S"): ("faceLexeme", (("lexeme", "RAISE_MOUTH_CORNERS"),)),
    ("blink", "blink"): ("faceFacs", (("au", "45"),)),  # BML 1.0 core has no blink element
})
# Jog code -> head lexeme. NOD and SHAKE are BML's core lexemes; the others are of BML's
# open set (a realizer that does not know one skips it; ruth:code keeps the exact code).
JOG_LEXEMES: Mapping[str, str] = MappingProxyType({
    "D": "NOD", "U": "NOD_UP", "F": "FORWARD", "B": "BACKWARD", "R": "TURN_RIGHT",
    "L": "TURN_LEFT", "J": "TILT_CLOCKWISE", "C": "TILT_COUNTERCLOCKWISE", "DR": "NOD_RIGHT",
    "UR": "NOD_UP_RIGHT", "DL": "NOD_LEFT", "UL": "NOD_UP_LEFT", "TL": "TILT_LEFT_NOD",
    "TR": "TILT_RIGHT_NOD",
})
# The behaviour's BML sync attributes and the action time each is tied to: face behaviours
# have start / attackPeak / relax / end; head behaviours start / stroke* / end (BML 1.0 4.3).
SYNC_ATTRIBUTES: Mapping[str, tuple[tuple[str, str], ...]] = MappingProxyType({
    "faceLexeme": (("start", "start"), ("attackPeak", "peak_start"), ("relax", "peak_end"),
                   ("end", "end")),
    "faceFacs": (("start", "start"), ("attackPeak", "peak_start"), ("relax", "peak_end"),
                 ("end", "end")),
    "head": (("start", "start"), ("strokeStart", "peak_start"), ("stroke", "peak"),
             ("strokeEnd", "peak_end"), ("end", "end")),
})


def sync_points(schedule: Schedule) -> list[tuple[str, float]]:
    """The speech's sync points in time order: ``w<i>`` at the start of word i, and
    ``w<n>`` (n words) at the end of the last word."""
    points = [(f"w{i}", w.start) for i, w in enumerate(schedule.words)]
    if schedule.words:
        points.append((f"w{len(schedule.words)}", schedule.words[-1].end))
    return points or [("w0", 0.0)]


def sync_reference(t: float, points: list[tuple[str, float]]) -> str:
    """``s1:<sync>`` at or before ``t`` (the first point for earlier times), with an offset."""
    chosen = points[0]
    for name, at in points:
        if at <= t + 1e-9:
            chosen = (name, at)
    offset = t - chosen[1]
    ref = f"{SPEECH_ID}:{chosen[0]}"
    if abs(offset) < 0.0005:
        return ref
    return f"{ref}{'+' if offset > 0 else '-'}{abs(offset):.3f}"


def _attrs(pairs: list[tuple[str, str]]) -> str:
    return "".join(f" {k}={quoteattr(v)}" for k, v in pairs)


def _speech(schedule: Schedule) -> str:
    parts = []
    for i, w in enumerate(schedule.words):
        extra = [(f"ruth:{k}", v if v is not None else "") for k, v in w.attrs
                 if XML_NAME.fullmatch(k)]  # a name XML cannot hold is left out
        parts.append(f"<sync id=\"w{i}\"{_attrs(extra)}/>{escape(w.text)} ")
    text = "".join(parts).rstrip()
    return (f'  <speech id="{SPEECH_ID}" ruth:voice={quoteattr(schedule.voice or "")}>\n'
            f'    <text>{text}<sync id="w{len(schedule.words)}"/></text>\n  </speech>\n')


def _behaviour(a: Action, index: int, points: list[tuple[str, float]]) -> str:
    code = a.label.removesuffix(BATON_MARK)
    if a.channel == "jog":
        element, fixed = "head", [("lexeme", JOG_LEXEMES.get(code, code)), ("repetition", "1")]
    else:
        element, pairs = FACE_BEHAVIOURS[(a.channel, code)]
        fixed = list(pairs)
    times = {"start": a.start, "peak_start": a.peak_start, "peak_end": a.peak_end, "end": a.end,
             "peak": (a.peak_start + a.peak_end) / 2.0}
    syncs = [(name, sync_reference(times[key], points)) for name, key in SYNC_ATTRIBUTES[element]]
    pairs_out = [("id", f"{a.channel}{index}"), *fixed, ("amount", f"{a.intensity:g}"), *syncs,
                 ("ruth:code", a.label), ("ruth:kind", a.kind),
                 ("ruth:words", f"{a.first_word}-{a.last_word}")]
    return f"  <{element}{_attrs(pairs_out)}/>\n"


def export_bml(schedule: Schedule, bml_id: str = "ruth1") -> bytes:
    """The BML document (UTF-8)."""
    points = sync_points(schedule)
    body = _speech(schedule)
    body += "".join(_behaviour(a, i, points) for i, a in enumerate(schedule.actions)
                    if a.channel == "jog" or (a.channel, a.label.removesuffix(BATON_MARK)) in FACE_BEHAVIOURS)
    text = (f'<?xml version="1.0" encoding="UTF-8"?>\n'
            f'<bml xmlns="{BML_NS}" xmlns:ruth="{RUTH_NS}" id={quoteattr(bml_id)} '
            f'characterId="RUTH">\n{body}</bml>\n')
    return text.encode("utf-8")
