"""The `ruth` command as a user runs it: a real process, real Festival."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import soundfile

REPO = Path(__file__).resolve().parents[1]
FIGURE6 = REPO / "examples" / "figure6.ruth"


def ruth(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "ruth_engine", *args], capture_output=True,
                          text=True, timeout=120, cwd=cwd)


@pytest.mark.festival
def test_synth_writes_speech_and_schedule(tmp_path: Path) -> None:
    out = tmp_path / "fig6"
    result = ruth("synth", str(FIGURE6), "-o", str(out))
    assert result.returncode == 0, result.stderr
    assert f"speech:   {out / 'speech.wav'}" in result.stdout
    assert sorted(p.name for p in out.iterdir()) == ["schedule.json", "speech.wav"]
    schedule = json.loads((out / "schedule.json").read_text())
    info = soundfile.info(str(out / "speech.wav"))
    assert schedule["format"] == "ruth-schedule" and schedule["audio"] == "speech.wav"
    assert schedule["duration"] == pytest.approx(info.duration, abs=1e-4)
    assert len(schedule["phrases"]) == 3
    assert oct(os.stat(out / "speech.wav").st_mode & 0o777) != "0o600"


@pytest.mark.festival
@pytest.mark.parametrize("voice", ["ked", "slt"])
def test_synth_other_voices(tmp_path: Path, voice: str) -> None:
    result = ruth("synth", str(FIGURE6), "-o", str(tmp_path), "--voice", voice)
    assert result.returncode == 0, result.stderr
    assert json.loads((tmp_path / "schedule.json").read_text())["voice"] == voice


BROKEN = """((far ((accent "H*") (jog "XX")))
 (greater ((tone "L-")))
 (than ((brow "1+2*")))
 (any ((accent "H*") (tone "L-L%"))))
"""


def test_bad_markup_writes_nothing_and_exits_2(tmp_path: Path) -> None:
    source = tmp_path / "broken.ruth"
    source.write_text(BROKEN)
    out = tmp_path / "out"
    result = ruth("synth", str(source), "-o", str(out))
    assert result.returncode == 2
    assert f"{source}:1:22: unknown jog code" in result.stderr and "XX" in result.stderr
    assert not out.exists()


def test_bad_markup_keeps_an_existing_output_folder_untouched(tmp_path: Path) -> None:
    source = tmp_path / "broken.ruth"
    source.write_text("((far ((accent \"H*\")))")
    out = tmp_path / "out"
    out.mkdir()
    (out / "speech.wav").write_bytes(b"old")
    assert ruth("synth", str(source), "-o", str(out)).returncode == 2
    assert [p.name for p in out.iterdir()] == ["speech.wav"]
    assert (out / "speech.wav").read_bytes() == b"old"


def test_check_lists_every_problem(tmp_path: Path) -> None:
    source = tmp_path / "broken.ruth"
    source.write_text(BROKEN)
    result = ruth("check", str(source))
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert lines[-1] == "2 problems"
    assert lines[0].startswith(f"{source}:1:22: unknown jog code on word 'far' (found 'XX')")
    assert lines[0].endswith("expected one of D, U, F, B, R, L, J, C, DR, UR, DL, UL, TL, TR, "
                             "D*, U*, F*, B*, R*, L*, J*, C*, DR*, UR*, DL*, UL*, TL*, TR*")
    assert lines[1].startswith(f"{source}:3:9: baton '1+2*' on word 'than' needs a pitch accent")


def test_check_accepts_the_bundled_example() -> None:
    result = ruth("check", str(FIGURE6))
    assert result.returncode == 0
    assert "OK: 8 words, 3 phrases" in result.stdout


def test_check_refuses_a_hostile_word(tmp_path: Path) -> None:
    source = tmp_path / "hostile.ruth"
    source.write_text('(("x\\"))) (system \\"touch /tmp/p\\") (quote ((\\"y" '
                      '((accent "H*") (tone "L-L%"))))')
    result = ruth("check", str(source))
    assert result.returncode == 2
    assert "word cannot be spoken" in result.stderr


def test_missing_file_is_a_clear_error(tmp_path: Path) -> None:
    result = ruth("synth", str(tmp_path / "nope.ruth"), "-o", str(tmp_path / "o"))
    assert result.returncode == 2
    assert "nope.ruth" in result.stderr
    assert "Traceback" not in result.stderr


def test_bad_rules_file_is_a_clear_error(tmp_path: Path) -> None:
    rules = tmp_path / "rules.toml"
    rules.write_text("[brow.baton]\nattack = -1\n")
    result = ruth("synth", str(FIGURE6), "-o", str(tmp_path / "o"), "--rules", str(rules))
    assert result.returncode == 2
    assert "brow.baton.attack" in result.stderr
    assert not (tmp_path / "o").exists()


@pytest.mark.festival
def test_rules_file_changes_the_schedule(tmp_path: Path) -> None:
    rules = tmp_path / "rules.toml"
    rules.write_text("[brow.underliner]\nintensity = 0.25\n")
    assert ruth("synth", str(FIGURE6), "-o", str(tmp_path), "--rules", str(rules)).returncode == 0
    actions = json.loads((tmp_path / "schedule.json").read_text())["actions"]
    assert [a["intensity"] for a in actions if a["channel"] == "brow"] == [0.25]


def test_annotate_prints_valid_markup(tmp_path: Path) -> None:
    result = ruth("annotate", "The odds are long. Is it an asteroid?")
    assert result.returncode == 0, result.stderr
    assert '(tone "L-L%")' in result.stdout and '(tone "H-H%")' in result.stdout
    source = tmp_path / "a.ruth"
    source.write_text(result.stdout)
    assert ruth("check", str(source)).returncode == 0


def test_annotate_of_nothing_is_bad_input() -> None:
    result = ruth("annotate", "  ...  ")
    assert result.returncode == 2
    assert "error" in result.stderr


def test_voices_lists_the_three() -> None:
    result = ruth("voices")
    assert result.returncode == 0
    names = [line.split(":")[0] for line in result.stdout.splitlines()]
    assert names == ["kal (default)", "ked", "slt"]


@pytest.mark.parametrize("command", [[], ["synth"], ["check"], ["annotate"], ["voices"]])
def test_help_everywhere(command: list[str]) -> None:
    result = ruth(*command, "--help")
    assert result.returncode == 0
    assert "usage: ruth" in result.stdout


def test_console_script_is_installed() -> None:
    script = Path(sys.executable).parent / "ruth"
    assert script.exists()
    result = subprocess.run([str(script), "--version"], capture_output=True, text=True)
    assert result.stdout.startswith("ruth ")
