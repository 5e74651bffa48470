"""The coarticulation and jog files: defaults, user files laid over them, and errors that
name the file and the key."""

from __future__ import annotations

from pathlib import Path

import pytest

from ruth_engine.animate import (AnimationConfigError, default_coarticulation, default_jogs,
                                 load_coarticulation, load_jogs)
from ruth_engine.errors import RuthError
from ruth_engine.face.params import SPEECH_DEFORMATIONS
from ruth_engine.schedule.visemes import viseme_classes
from ruth_engine.vocab import JOG_CODES

JAW = SPEECH_DEFORMATIONS.index("jaw")


def goal(cls: str, name: str) -> float:
    return default_coarticulation().visemes[cls].goals[SPEECH_DEFORMATIONS.index(name)]


def test_defaults_cover_every_viseme_class_with_sensible_goals() -> None:
    model = default_coarticulation()
    assert tuple(model.visemes) == viseme_classes()
    assert model.source == "<default coarticulation>"
    assert all(g == 0.0 for g in model.visemes["sil"].goals)
    assert 0.6 <= goal("aa", "jaw") <= 0.8
    for cls in ("oh", "ou"):
        assert goal(cls, "round_upper") > 0.5 and goal(cls, "lower_lower") > 0.4
    assert goal("E", "stretch") > 0.3 and goal("ih", "stretch") > 0.4
    assert min(goal("CH", n) for n in ("pout_lower", "raise_upper", "round_upper")) > 0.3
    assert goal("RR", "round_upper") > 0.2
    assert goal("FF", "tuck_lower") > 0.8 and goal("TH", "tongue_out") > 0.5
    assert goal("DD", "tongue_up") > 0.5
    assert model.visemes["PP"].alpha[JAW] == 1.0  # FaceFX: p b m dominate most
    assert all(v.lead == 0.03 for v in model.visemes.values())
    assert [c.viseme for c in model.constraints] == ["PP", "FF", "TH", "DD"]
    assert model.constraints[0].hold >= 0.04


def test_default_jogs_cover_figure8() -> None:
    jogs = default_jogs()
    assert tuple(jogs.codes) == tuple(JOG_CODES)


def write(tmp_path: Path, text: str, name: str = "mine.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, "utf-8")
    return path


def test_a_user_file_is_laid_over_the_defaults(tmp_path: Path) -> None:
    path = write(tmp_path, """
[timing]
lead = 0.05

[visemes.aa]
goals = { jaw = 0.5 }
lead = 0.0

[constraints.SS]
max = { jaw = 0.05 }
hold = 0.02
""")
    model = load_coarticulation(path)
    assert model.source == str(path)
    aa = model.visemes["aa"]
    assert aa.goals[JAW] == 0.5
    assert aa.goals[SPEECH_DEFORMATIONS.index("stretch")] == goal("aa", "stretch")  # kept
    assert aa.lead == 0.0 and model.visemes["PP"].lead == 0.05
    assert [c.viseme for c in model.constraints][-1] == "SS"


def test_a_user_jog_file_is_laid_over_the_defaults(tmp_path: Path) -> None:
    jogs = load_jogs(write(tmp_path, "[codes.D]\nbaton = 2.5\n"))
    assert jogs.codes["D"].baton == 2.5
    assert jogs.codes["D"].underliner == default_jogs().codes["D"].underliner


@pytest.mark.parametrize("text, key, message", [
    ("[visemes.aa]\nalpah = 0.5\n", "visemes.aa.alpah", "unknown key; expected one of alpha"),
    ("[visemes.XX]\nalpha = 0.5\n", "visemes.XX",
     "unknown viseme class; expected one of sil, PP"),
    ("[visemes.PP]\nalpha = 0\n", "visemes.PP.alpha", "= 0; expected a number in (0, 1]"),
    ("[visemes.PP]\nalpha = 'high'\n", "visemes.PP.alpha", "= 'high'; expected a number"),
    ("[visemes.aa]\ngoals = { jaww = 0.5 }\n", "visemes.aa.goals.jaww",
     "unknown parameter; expected one of jaw, stretch"),
    ("[visemes.aa]\ngoals = { jaw = 1.5 }\n", "visemes.aa.goals.jaw",
     "= 1.5; expected a number in [0, 1]"),
    ("[visemes.aa]\ntheta_carryover = -1\n", "visemes.aa.theta_carryover",
     "expected a number in (0, 1000]"),
    ("visemes = 3\n", "visemes", "must be a table, not 3"),
    ("[timing]\nlead = 0.5\n", "timing.lead", "= 0.5; expected a number in [0, 0.2]"),
    ("[constraints.QQ]\nhold = 0.1\n", "constraints.QQ", "unknown viseme class"),
    ("[constraints.PP]\nmax = { smile = 0.1 }\n", "constraints.PP.max.smile",
     "unknown parameter"),
    ("[smile]\nalpha = 2\n", "smile.alpha", "expected a number in [0, 1]"),
])
def test_bad_coarticulation_files_name_the_file_and_key(tmp_path: Path, text: str, key: str,
                                                        message: str) -> None:
    path = write(tmp_path, text)
    with pytest.raises(AnimationConfigError) as info:
        load_coarticulation(path)
    assert (info.value.source, info.value.key) == (str(path), key)
    assert message in str(info.value)
    assert str(info.value).startswith(f"{path}: {key}: ")
    assert isinstance(info.value, RuthError)


@pytest.mark.parametrize("text, key, message", [
    ("[codes.X]\nbaton = 1\n", "codes.X", "unknown jog code; expected one of D, U"),
    ("[codes.D]\ndirection = { head_tilt = 1 }\n", "codes.D.direction.head_tilt",
     "unknown parameter; expected one of head_pitch, head_yaw"),
    ("[codes.D]\nbaton = 90\n", "codes.D.baton", "= 90; expected a number in [0, 45]"),
])
def test_bad_jog_files_name_the_file_and_key(tmp_path: Path, text: str, key: str,
                                             message: str) -> None:
    path = write(tmp_path, text)
    with pytest.raises(AnimationConfigError) as info:
        load_jogs(path)
    assert (info.value.source, info.value.key) == (str(path), key)
    assert message in str(info.value)


def test_unreadable_and_invalid_files(tmp_path: Path) -> None:
    missing = tmp_path / "nope.toml"
    with pytest.raises(AnimationConfigError, match="nope.toml: cannot read the coarticulation"):
        load_coarticulation(missing)
    bad = write(tmp_path, "[visemes\n")
    with pytest.raises(AnimationConfigError, match="mine.toml: not valid TOML"):
        load_jogs(bad)
