"""The feedback demo: its sounds' log is what the sounds measure, and every timing file is
a valid schedule with the right mouth and actions of the sound's polarity."""

from __future__ import annotations

import random
import subprocess
import sys
from pathlib import Path

import pytest
import soundfile

from ruth_engine.apps.acknowledgements import load_acknowledgements, log_path, measure
from ruth_engine.apps.feedback import feedback_schedule, next_command
from ruth_engine.live.commands import Play, parse_command
from ruth_engine.schedule.io import load_schedule, schedule_from_json, schedule_to_json


def test_the_log_is_what_the_sounds_measure() -> None:
    sounds = load_acknowledgements()
    assert {s.polarity for s in sounds} == {"positive", "negative"}
    assert {s.mouth for s in sounds} == {"open", "closed"}
    for sound in sounds:
        samples, rate = soundfile.read(log_path().parent / sound.file, dtype="float32")
        m = measure(samples, rate)
        assert (m["start"], m["peak"], m["end"], m["mouth"], m["polarity"]) == (
            sound.start, sound.peak, sound.end, sound.mouth, sound.polarity), sound.name
        assert 0 < sound.start < sound.peak <= sound.end < sound.duration


def test_timing_files_follow_the_sound() -> None:
    rng = random.Random(5)
    for sound in load_acknowledgements():
        for _ in range(10):
            schedule = feedback_schedule(sound, rng, sound.file)
            assert schedule_from_json(schedule_to_json(schedule)) == schedule
            viseme = schedule.visemes[1]
            assert viseme.viseme == ("PP" if sound.mouth == "closed" else "aa")
            assert (viseme.start, viseme.end) == (sound.start, sound.end)
            kinds = {(a.channel, a.label) for a in schedule.actions}
            assert ("blink", "blink") in kinds
            brows = {label for channel, label in kinds if channel == "brow"}
            assert brows <= ({"1+2"} if sound.polarity == "positive" else {"4"})
            for action in schedule.actions:
                assert 0.0 <= action.start <= action.peak_start <= action.peak_end <= action.end
                assert action.end <= schedule.duration + 1e-9


def test_commands_are_play_commands(tmp_path: Path) -> None:
    rng = random.Random(1)
    sounds = load_acknowledgements()
    line, path = next_command(rng, sounds, tmp_path, 0)
    command = parse_command(line)
    assert isinstance(command, Play) and command.schedule == path
    assert command.audio.exists() and load_schedule(path).duration > 0.5


@pytest.mark.festival
def test_the_sounds_are_made_again_byte_for_byte(tmp_path: Path) -> None:
    script = Path(__file__).resolve().parents[2] / "tools" / "make_acknowledgements.py"
    done = subprocess.run([sys.executable, str(script), str(tmp_path)], capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    for made in sorted(tmp_path.iterdir()):
        assert made.read_bytes() == (log_path().parent / made.name).read_bytes(), made.name
