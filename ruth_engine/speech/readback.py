"""Parse the RUTH layer's reply lines into a :class:`TimedUtterance`.

Festival numbers words and syllables from 1 (0 means "none", e.g. a pause segment).
One markup word may have been said as several Festival words ("five hundred"): the
``owner`` table maps each Festival word to its markup word.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

from ruth_engine.errors import FestivalError
from ruth_engine.timed import F0Target, TimedPhone, TimedSyllable, TimedUtterance, TimedWord, ToneEvent
from ruth_engine.vocab import ACCENTS, INITIAL_TONES

VOWELS = frozenset("aa ae ah ao aw ax axr ay eh el em en er ey ih iy ow oy uh uw".split())
BREAK_INDEX = {"NB": 1, "B": 3, "BB": 4}
# Festival prints single-precision times (0.22000001): keep microseconds, drop the noise.
TIME_DECIMALS = 6


def _time(text: str) -> float:
    return round(float(text), TIME_DECIMALS)


@dataclass(frozen=True)
class RawReply:
    words: list[tuple[str, float, float, str]]  # name, start, end, pbreak
    syllables: list[tuple[int, int, float, float]]  # festival word (1-based), stress, start, end
    segments: list[tuple[str, int, float, float]]  # name, syllable (1-based, 0 none), start, end
    events: list[tuple[str, int]]  # label, syllable (1-based)
    targets: list[F0Target]
    dropped: list[F0Target]
    sample_rate_hz: int
    num_samples: int


def parse_reply(reply: Sequence[Sequence[str]]) -> RawReply:
    raw = RawReply([], [], [], [], [], [], 0, 0)
    sample_rate, num_samples, ok = 0, 0, False
    for fields in reply:
        kind, values = fields[0], fields[1:]
        try:
            if kind == "WORD":
                raw.words.append((values[0], _time(values[1]), _time(values[2]), values[3]))
            elif kind == "SYL":
                raw.syllables.append((int(values[0]), int(values[1]), _time(values[2]),
                                      _time(values[3])))
            elif kind == "SEG":
                raw.segments.append((values[0], int(values[1]), _time(values[2]),
                                     _time(values[3])))
            elif kind == "EVENT":
                raw.events.append((values[0], int(values[1])))
            elif kind in ("TARGET", "DROP"):
                target = F0Target(_time(values[0]), round(float(values[1]), 3))
                (raw.targets if kind == "TARGET" else raw.dropped).append(target)
            elif kind == "WAVE":
                sample_rate, num_samples = int(values[0]), int(values[1])
            elif kind == "OK":
                ok = True
        except (IndexError, ValueError) as exc:
            raise FestivalError(f"unexpected reply line from Festival: {fields!r} ({exc})") from exc
    if not ok:
        raise FestivalError("Festival could not synthesise the utterance")
    return replace(raw, sample_rate_hz=sample_rate, num_samples=num_samples)


def timed_utterance(raw: RawReply, texts: Sequence[str], owner: Sequence[int]) -> TimedUtterance:
    """Build the utterance in markup words: ``texts[i]`` is markup word i, ``owner[j]`` the
    markup word that Festival word j (0-based) belongs to."""
    words = _words(raw, texts, owner)
    phones_by_syl = _phones_by_syllable(raw)
    accents = {syl - 1: label for label, syl in raw.events if label in ACCENTS}
    syllables = tuple(
        _syllable(i, raw.syllables[i], owner, accents.get(i), phones_by_syl.get(i, []))
        for i in range(len(raw.syllables))
    )
    duration = raw.num_samples / raw.sample_rate_hz if raw.sample_rate_hz else 0.0
    # Festival's label times are single precision: the last can pass the wave's end by 1e-7.
    phones = tuple(
        TimedPhone(name, min(start, duration), min(end, duration), syl - 1 if syl else None,
                   syllables[syl - 1].word if syl else None)
        for name, syl, start, end in raw.segments
    )
    events = tuple(_event(label, syl - 1, syllables) for label, syl in raw.events if syl)
    return TimedUtterance(words, syllables, phones, tuple(sorted(events, key=lambda e: e.time)),
                          tuple(raw.targets), duration, tuple(raw.dropped))


def _words(raw: RawReply, texts: Sequence[str], owner: Sequence[int]) -> tuple[TimedWord, ...]:
    if len(raw.words) != len(owner):
        raise FestivalError(f"Festival returned {len(raw.words)} words for {len(owner)} sent")
    words = []
    for index, text in enumerate(texts):
        mine = [raw.words[j] for j, o in enumerate(owner) if o == index]
        words.append(TimedWord(text, mine[0][1], mine[-1][2], BREAK_INDEX.get(mine[-1][3], 1)))
    return tuple(words)


def _phones_by_syllable(raw: RawReply) -> dict[int, list[tuple[str, float, float]]]:
    table: dict[int, list[tuple[str, float, float]]] = {}
    for name, syl, start, end in raw.segments:
        if syl:
            table.setdefault(syl - 1, []).append((name, start, end))
    return table


def _syllable(index: int, values: tuple[int, int, float, float], owner: Sequence[int],
              accent: str | None, phones: list[tuple[str, float, float]]) -> TimedSyllable:
    festival_word, stress, start, end = values
    vowel = next(((s, e) for name, s, e in phones if name in VOWELS), (start, end))
    return TimedSyllable(owner[festival_word - 1], start, end, stress, accent, vowel[0], vowel[1])


def _event(label: str, syl: int, syllables: tuple[TimedSyllable, ...]) -> ToneEvent:
    syllable = syllables[syl]
    if label in ACCENTS:
        time = syllable.vowel_mid
    else:
        time = syllable.start if label in INITIAL_TONES else syllable.end
    return ToneEvent(label, syl, round(time, TIME_DECIMALS))
