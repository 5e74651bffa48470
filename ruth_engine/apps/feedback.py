"""``ruth feedback``: the paper's feedback demonstration. Every few seconds it tells RUTH to
play an acknowledgement sound with a new animation timing file made for it on the fly: a
randomised selection of actions — blinks, the mouth shapes for that sound (closed for
"mm-hmm", open for "uh-huh"), perhaps a head jog, perhaps a brow action. Positive sounds
go with nods and raised brows, negative (confused) ones with frowns and a tilt.

It writes ``play AUDIO SCHEDULE`` commands to stdout (``ruth feedback | ruth live``), each
also on stderr, or sends them through :class:`~ruth_engine.live.client.LiveClient`
(``--connect``).
"""

from __future__ import annotations

import random
from pathlib import Path

from ruth_engine.apps.acknowledgements import Acknowledgement, load_acknowledgements, log_path
from ruth_engine.schedule.io import save_schedule
from ruth_engine.schedule.model import Action, Phone, Phrase, Schedule, Syllable, Viseme, Word

# Blink ramps as the rules file's [blink]: fast close, brief hold, slow open.
BLINK_CLOSE, BLINK_CLOSED, BLINK_OPEN = 0.07, 0.03, 0.17
NOD_ATTACK, NOD_DECAY = 0.15, 0.22
POSITIVE_JOGS = ("D*", "D*", "DR*", "DL*")  # nods, mostly straight down
NEGATIVE_JOGS = ("TL*", "TR*", "B*")  # a tilt, or taken aback


def feedback_schedule(sound: Acknowledgement, rng: random.Random, audio: str) -> Schedule:
    """A timing file for ``sound``: its mouth shape over the sound, a blink or two, and by
    chance a jog and a brow action of the sound's polarity."""
    mouth = ("m", "PP") if sound.mouth == "closed" else ("ah", "aa")
    word = Word(sound.text, sound.start, sound.end,
                (("feedback", sound.polarity), ("mouth", sound.mouth)))
    phones = (Phone("pau", 0.0, sound.start, None), Phone(mouth[0], sound.start, sound.end, 0),
              Phone("pau", sound.end, sound.duration, None))
    visemes = (Viseme("sil", "pau", 0.0, sound.start), Viseme(mouth[1], mouth[0], sound.start,
                                                                 sound.end),
               Viseme("sil", "pau", sound.end, sound.duration))
    actions = _blinks(sound, rng) + _jog(sound, rng) + _brow(sound, rng)
    return Schedule(audio=audio, duration=sound.duration, words=(word,),
                    syllables=(Syllable(0, sound.start, sound.end, 1, None, sound.peak),),
                    phones=phones, tones=(), visemes=visemes,
                    phrases=(Phrase(sound.start, sound.end, 0, 0, "H"),),
                    actions=tuple(sorted(actions, key=lambda a: a.start)))


def _blinks(sound: Acknowledgement, rng: random.Random) -> list[Action]:
    times = [rng.uniform(0.0, max(0.01, sound.duration - 0.3))]
    if rng.random() < 0.3:
        times.append(min(sound.duration - 0.27, times[0] + rng.uniform(0.4, 0.8)))
    return [Action("blink", "blink", "blink", t, t + BLINK_CLOSE, t + BLINK_CLOSE + BLINK_CLOSED,
                   t + BLINK_CLOSE + BLINK_CLOSED + BLINK_OPEN, 1.0, 0, 0)
            for t in times if t >= 0.0]


def _jog(sound: Acknowledgement, rng: random.Random) -> list[Action]:
    chance = 0.8 if sound.polarity == "positive" else 0.6
    if rng.random() >= chance:
        return []
    code = rng.choice(POSITIVE_JOGS if sound.polarity == "positive" else NEGATIVE_JOGS)
    peak = sound.peak
    return [Action("jog", code, "baton", max(0.0, peak - NOD_ATTACK), peak, peak,
                   min(sound.duration, peak + NOD_DECAY), round(rng.uniform(0.6, 1.0), 2), 0, 0)]


def _brow(sound: Acknowledgement, rng: random.Random) -> list[Action]:
    chance = 0.5 if sound.polarity == "positive" else 0.85
    if rng.random() >= chance:
        return []
    code = "1+2" if sound.polarity == "positive" else "4"
    start = max(0.0, sound.start - 0.1)
    end = min(sound.duration, sound.end + 0.25)
    return [Action("brow", code, "underliner", start, min(sound.peak, sound.start + 0.1),
                   max(sound.peak, sound.end - 0.05), end, round(rng.uniform(0.6, 1.0), 2), 0, 0)]


def feedback_commands(count: int, seed: int | None, out: Path) -> list[tuple[str, Path]]:
    """``count`` play commands (or endless with count 0: see :func:`next_command`)."""
    rng = random.Random(seed)
    sounds = load_acknowledgements()
    return [next_command(rng, sounds, out, i) for i in range(count)]


def next_command(rng: random.Random, sounds: tuple[Acknowledgement, ...], out: Path,
                 index: int) -> tuple[str, Path]:
    """One ``play`` command: a sound chosen at random and a new timing file for it."""
    sound = rng.choice(sounds)
    audio = log_path().parent / sound.file
    schedule_path = out / f"feedback-{index + 1:04d}-{sound.name}.json"
    save_schedule(feedback_schedule(sound, rng, str(audio)), schedule_path)
    return f"play {_quote(audio)} {_quote(schedule_path)}", schedule_path


def _quote(path: Path) -> str:
    import shlex

    return shlex.quote(str(path))
