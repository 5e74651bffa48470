"""Issue 12's closure measure on any schedule: at the middle of every p, b, m, how much of the
dark mouth-inside area of an open vowel the mouth close-up shows (the goal: at most 3%).

    .venv/bin/python tools/closure_check.py DIR/schedule.json [...] [--rate 1.0 --rate 1.6]
    .venv/bin/python tools/closure_check.py --text "Bob's pup peeped at mum" [--smile] [--voice V]

A schedule from `ruth synth` (Festival) or from `ruth align` (a recording: the rules' lips on
real speech timing), or ``--text``: plain words said by Festival with an accent on the first
and the second-to-last word, a final L-L%, and with ``--smile`` a smile underliner over the
whole phrase (as tests/render/test_closures.py builds its utterances). ``--rate`` plays the
schedule that many times faster (every time divided by it). Prints one line per bilabial and
the worst share per schedule and rate; exit 1 when any exceeds 3% (or no bilabial is found),
2 on bad input. Needs an OpenGL context (moderngl standalone, EGL: no display).
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from ruth_engine.animate.track import params_at  # noqa: E402
from ruth_engine.face import FaceParams  # noqa: E402
from ruth_engine.markup.reader import parse_markup  # noqa: E402
from ruth_engine.render.mouth import dark_area  # noqa: E402
from ruth_engine.schedule.derive import derive_schedule  # noqa: E402
from ruth_engine.schedule.io import load_schedule  # noqa: E402
from ruth_engine.schedule.model import Schedule  # noqa: E402
from ruth_engine.schedule.rate import at_rate  # noqa: E402

MAX_SHARE = 0.03
BILABIALS = frozenset({"p", "b", "m"})
OPEN_VOWEL = FaceParams(jaw=0.7, stretch=0.1, lower_lower=0.1)  # the aa viseme's goals
SIZE = (320, 240)


def markup_of(text: str, smile: bool) -> str:
    words = re.findall(r"[A-Za-z']+", text)
    if not words or (smile and len(words) < 2):
        raise SystemExit(f"closure_check: {text!r}: give at least {2 if smile else 1} words")
    items = []
    for i, w in enumerate(words):
        last = i == len(words) - 1
        attrs = ['(accent "H*")'] if i in (0, len(words) - 2) or last else []
        if smile and i == 0:
            attrs.append('(smile "S")')
        if last:
            attrs += ['(tone "L-L%")'] + (["(smile)"] if smile else [])
        items.append(f"({w} ({' '.join(attrs)}))" if attrs else f"({w})")
    return "(" + " ".join(items) + ")"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("schedules", nargs="*", type=Path, help="schedule.json files")
    parser.add_argument("--text", action="append", default=[], help="words for Festival to say")
    parser.add_argument("--smile", action="store_true", help="with --text: smiling throughout")
    parser.add_argument("--voice", default=None, help="with --text: a Festival voice")
    parser.add_argument("--rate", type=float, action="append", default=[],
                        help="play N times faster (repeatable; default 1)")
    args = parser.parse_args()
    if not args.schedules and not args.text:
        parser.error("give schedule files or --text")
    schedules: list[tuple[str, Schedule]] = []
    try:
        for path in args.schedules:
            schedules.append((str(path), load_schedule(path)))
    except Exception as exc:  # noqa: BLE001 - any unreadable schedule: say which and why
        print(f"closure_check: {exc}", file=sys.stderr)
        return 2
    if args.text:
        from ruth_engine.speech.synthesize import synthesize
        from ruth_engine.speech.voices import DEFAULT_VOICE
        from ruth_engine.errors import RuthError
        for text in args.text:
            try:
                parsed = parse_markup(markup_of(text, args.smile))
                speech = synthesize(parsed, args.voice or DEFAULT_VOICE)
            except RuthError as exc:
                print(f"closure_check: {text!r}: {exc}", file=sys.stderr)
                return 2
            name = f"{text!r}{' smiling' if args.smile else ''} ({speech.voice})"
            schedules.append((name, derive_schedule(parsed, speech.utterance, "speech.wav",
                                                    voice=speech.voice)))

    from ruth_engine.render.offscreen import Offscreen
    off = Offscreen(SIZE, supersample=1)
    open_area = dark_area(off.image(OPEN_VOWEL, "mouth"))
    worst_all = 0.0
    for name, base in schedules:
        for rate in args.rate or [1.0]:
            schedule = at_rate(base, rate)
            bilabials = [v for v in schedule.visemes if v.phone in BILABIALS]
            if not bilabials:
                print(f"{name} x{rate:g}: no p, b or m")
                worst_all = max(worst_all, 1.0)
                continue
            shares = []
            for v in bilabials:
                t = 0.5 * (v.start + v.end)
                params = params_at(schedule, t)
                share = dark_area(off.image(params, "mouth")) / open_area
                shares.append(share)
                print(f"  {v.phone} at {t:.3f} s (smile {params.smile:.2f}, jaw {params.jaw:.2f}):"
                      f" {100 * share:.2f}%")
            print(f"{name} x{rate:g}: {len(bilabials)} bilabials, worst {100 * max(shares):.2f}%"
                  f" of an open vowel's dark area (limit {100 * MAX_SHARE:.0f}%)")
            worst_all = max(worst_all, max(shares))
    return 0 if worst_all <= MAX_SHARE else 1


if __name__ == "__main__":
    raise SystemExit(main())
