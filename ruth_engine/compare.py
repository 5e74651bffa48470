"""Coded against predicted, as a table: ``ruth compare`` and ``ruth batch --compare``.

One row per coded facial action (``Schedule.coded``, the coder's record) with the action
RUTH's rules predict for it (``match_actions``, ruth_engine/schedule/coded.py): coded and
predicted times, and the differences, coded minus predicted, in milliseconds. A short
summary per channel gives, for each difference, its count, median and interquartile range.

With measured tracks (``ruth import-openface``'s measured.json) a third column: for each row
the time the action's measured track peaks near the coded action (``measured_peak``,
``ruth_engine.importers.openface.measured_peak``: within the coded interval, or about the
coded point, 0.25 s either side; the predicted action's span where nothing was coded) and
``measured_delta_ms``, measured minus coded (the coded peak, or the coded interval's middle).
"""

from __future__ import annotations

import csv
import io
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from ruth_engine.importers.openface import ACTION_TRACKS, Measured, measured_peak
from ruth_engine.schedule.coded import Match, match_actions
from ruth_engine.schedule.model import Schedule
from ruth_engine.vocab import BATON_MARK

COMPARISON_NAME = "comparison.csv"
SUMMARY_NAME = "comparison-summary.csv"
COLUMNS = ("item", "channel", "label", "kind", "tier", "coded_start", "coded_peak",
           "coded_end", "predicted_label", "predicted_start", "predicted_peak_start",
           "predicted_peak_end", "predicted_end", "onset_delta_ms", "peak_delta_ms",
           "offset_delta_ms")
DELTAS = ("onset", "peak", "offset")
SUMMARY_COLUMNS = ("channel", "coded", "matched") + tuple(
    f"{d}_{what}" for d in DELTAS for what in ("n", "median_ms", "iqr_ms"))
MEASURED_COLUMNS = ("measured_track", "measured_peak", "measured_delta_ms")
MEASURED_SUMMARY = tuple(f"measured_{what}" for what in ("n", "median_ms", "iqr_ms"))


@dataclass(frozen=True)
class Row:
    item: str
    match: Match
    measured_track: str = ""  # the track looked at ("" without measurements or no track)
    measured_peak: float | None = None  # seconds in the audio; None: not measured there

    @property
    def measured_delta(self) -> float | None:
        """Measured peak minus the coded peak (or the coded interval's middle), seconds."""
        ref = coded_reference(self.match)
        return None if self.measured_peak is None or ref is None else self.measured_peak - ref

    def values(self) -> dict[str, str]:
        c, p = self.match.coded, self.match.predicted
        out = {"item": self.item, "channel": c.channel, "label": c.label, "kind": c.kind,
               "tier": c.tier, "coded_start": _s(c.start), "coded_peak": _s(c.peak),
               "coded_end": _s(c.end)}
        out |= {"predicted_label": p.label if p else "",
                "predicted_start": _s(p.start if p else None),
                "predicted_peak_start": _s(p.peak_start if p else None),
                "predicted_peak_end": _s(p.peak_end if p else None),
                "predicted_end": _s(p.end if p else None)}
        for name in DELTAS:
            out[f"{name}_delta_ms"] = _ms(delta(self.match, name))
        out |= {"measured_track": self.measured_track, "measured_peak": _s(self.measured_peak),
                "measured_delta_ms": _ms(self.measured_delta)}
        return out


def coded_reference(match: Match) -> float | None:
    """The coded time a measured peak is set against: the peak, else the interval's middle."""
    c = match.coded
    if c.peak is not None:
        return c.peak
    return None if c.start is None or c.end is None else (c.start + c.end) / 2


def with_measured(rows: Sequence[Row], measured: Measured) -> list[Row]:
    """The rows with the measured column: each action's track's peak near its coded times."""
    out = []
    for row in rows:
        c, p = row.match.coded, row.match.predicted
        track = ACTION_TRACKS.get((c.channel, c.label.removesuffix(BATON_MARK)), "")
        times = [t for t in (c.start, c.peak, c.end) if t is not None]
        if not times and p is not None:
            times = [p.start, p.end]
        peak = measured_peak(measured, track, min(times), max(times)) if track and times \
            else None
        out.append(Row(row.item, row.match, track, peak))
    return out


def delta(match: Match, name: str) -> float | None:
    """A difference of a match in seconds (``onset``, ``peak`` or ``offset``), or None."""
    return {"onset": match.onset_delta, "peak": match.peak_delta,
            "offset": match.offset_delta}[name]


def _s(value: float | None) -> str:
    return "" if value is None else repr(float(value))


def _ms(seconds: float | None) -> str:
    return "" if seconds is None else f"{seconds * 1000:.3f}"


def rows_of(item: str, schedule: Schedule) -> list[Row]:
    """One row per coded action, with its predicted action (``match_actions``); a coded
    underliner over one word, which RUTH animates as a baton (docs/tiers.md), is set
    against that baton when nothing else was matched to it."""
    matches = list(match_actions(schedule))
    used = {id(m.predicted) for m in matches if m.predicted is not None}
    for k, m in enumerate(matches):
        c = m.coded
        if m.predicted is not None or c.kind != "underliner" or c.start is None \
                or c.end is None:
            continue
        start, end = c.start, c.end
        baton = next((a for a in schedule.actions if id(a) not in used and a.kind == "baton"
                      and a.channel == c.channel and a.label == c.label + BATON_MARK
                      and start <= (a.peak_start + a.peak_end) / 2 <= end), None)
        if baton is not None:
            used.add(id(baton))
            matches[k] = Match(c, baton)
    return [Row(item, m) for m in matches]


def comparison_csv(rows: Iterable[Row], measured: bool = False) -> str:
    """The table; ``measured`` adds the measured columns (MEASURED_COLUMNS)."""
    out = io.StringIO()
    writer = csv.DictWriter(out, COLUMNS + MEASURED_COLUMNS if measured else COLUMNS,
                            lineterminator="\n", extrasaction="ignore")
    writer.writeheader()
    for row in rows:
        writer.writerow(row.values())
    return out.getvalue()


@dataclass(frozen=True)
class Spread:
    n: int
    median_ms: float | None
    iqr_ms: float | None


def spread(seconds: Sequence[float]) -> Spread:
    """Count, median and interquartile range (75th minus 25th percentile, linear) in ms."""
    if not seconds:
        return Spread(0, None, None)
    ms = np.asarray(seconds, dtype=np.float64) * 1000
    q1, median, q3 = np.percentile(ms, [25, 50, 75])
    return Spread(len(ms), float(median), float(q3 - q1))


def summary(rows: Sequence[Row]) -> list[dict[str, str]]:
    """Per channel (in the order met): coded count, matched count, spread of each delta,
    and of the measured-minus-coded delta."""
    channels = list(dict.fromkeys(r.match.coded.channel for r in rows))
    out = []
    for channel in channels:
        mine = [r for r in rows if r.match.coded.channel == channel]
        line = {"channel": channel, "coded": str(len(mine)),
                "matched": str(sum(r.match.predicted is not None for r in mine))}
        for name in DELTAS:
            values = [d for r in mine if (d := delta(r.match, name)) is not None]
            s = spread(values)
            line |= {f"{name}_n": str(s.n), f"{name}_median_ms": _fixed(s.median_ms),
                     f"{name}_iqr_ms": _fixed(s.iqr_ms)}
        s = spread([d for r in mine if (d := r.measured_delta) is not None])
        line |= {"measured_n": str(s.n), "measured_median_ms": _fixed(s.median_ms),
                 "measured_iqr_ms": _fixed(s.iqr_ms)}
        out.append(line)
    return out


def _fixed(value: float | None) -> str:
    return "" if value is None else f"{value:.1f}"


def summary_csv(rows: Sequence[Row], measured: bool = False) -> str:
    out = io.StringIO()
    writer = csv.DictWriter(out, SUMMARY_COLUMNS + MEASURED_SUMMARY if measured
                            else SUMMARY_COLUMNS, lineterminator="\n", extrasaction="ignore")
    writer.writeheader()
    writer.writerows(summary(rows))
    return out.getvalue()


def summary_lines(rows: Sequence[Row]) -> list[str]:
    """The summary as text: one line per channel."""
    if not rows:
        return ["no coded facial actions (brow, smile, jog, *_batons, blinks tiers) to compare"]
    lines = []
    for line in summary(rows):
        parts = [f"{line['channel']}: {line['coded']} coded, {line['matched']} predicted"]
        for name in DELTAS:
            if line[f"{name}_n"] != "0":
                parts.append(f"{name} {line[f'{name}_median_ms']} ms median, "
                             f"IQR {line[f'{name}_iqr_ms']} ms (n={line[f'{name}_n']})")
        if line["measured_n"] != "0":
            parts.append(f"measured - coded {line['measured_median_ms']} ms median, "
                         f"IQR {line['measured_iqr_ms']} ms (n={line['measured_n']})")
        lines.append("; ".join(parts))
    return lines


def comparison_files(rows: Sequence[Row], measured: bool = False) -> dict[str, bytes]:
    return {COMPARISON_NAME: comparison_csv(rows, measured).encode("utf-8"),
            SUMMARY_NAME: summary_csv(rows, measured).encode("utf-8")}
