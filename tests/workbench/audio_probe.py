"""Run by test_workbench_audio_pulse.py in a process of its own (PULSE_SERVER set): plays a
tone through the workbench's sound output on the animation clock and prints, as JSON, the
clock, the played time and the system clock every 10 ms; with ``--stop-after S``, stops
once S seconds have been heard."""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
from PySide6.QtCore import QCoreApplication, QTimer

from ruth_engine.live.clock import AnimationClock
from workbench.qt.audio import make_sound_output

RATE = 16000


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--hz", type=float, default=220.0)
    parser.add_argument("--stop-after", type=float, default=None)
    parser.add_argument("--steps", action="store_true", help="the frequency up by hz every 0.5 s")
    args = parser.parse_args()
    app = QCoreApplication([])
    sound = make_sound_output()
    if sound is None:
        print(json.dumps({"error": "no sound output"}))
        return
    t = np.arange(round(args.seconds * RATE)) / RATE
    hz = args.hz * (1 + np.floor(t / 0.5)) if args.steps else args.hz  # 0.5 s steps
    samples = (0.5 * np.sin(2 * np.pi * np.cumsum(hz * np.ones_like(t)) / RATE)).astype(np.float32)
    clock = AnimationClock(sound.played)
    rows: list[tuple[float, float, float]] = []
    sound.play(samples, RATE, 0.0, args.seconds)
    clock.play(0.0, args.seconds)
    started = time.monotonic()

    def sample() -> None:
        now, heard = clock.now(), sound.played()
        rows.append((time.monotonic(), heard, now))
        stopping = args.stop_after is not None and heard >= args.stop_after
        if stopping:
            sound.stop()
            clock.stop()
        if stopping or not clock.playing or time.monotonic() - started > args.seconds + 8:
            timer.stop()
            QTimer.singleShot(300, app.quit)  # let the sink run down before leaving

    timer = QTimer()
    timer.timeout.connect(sample)
    timer.start(10)
    app.exec()
    sound.close()
    print(json.dumps({"rows": rows, "playing_at_exit": clock.playing}))


if __name__ == "__main__":
    main()
