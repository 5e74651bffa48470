"""Each attack of issue 9, by hand: a clear error naming the file (exit 2), never a
traceback, a hang or a partial output. The mutation fuzzer (fuzzing.py) tries the rest."""

from __future__ import annotations

import re

import contextlib
import io
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from ruth_engine.batch import read_annotation
from ruth_engine.cli import main
from ruth_engine.numbers import spell_number
from ruth_engine.tiers.errors import TierFormatError
from ruth_engine.tiers.eaf import load_eaf
from workbench.autosave import Autosaver, state_dir_problem
from workbench.docfile import DocumentFileError, Media, WorkbenchFile, document_text, load_document

ROOT = Path(__file__).resolve().parents[2]
FIGURE6 = ROOT / "examples" / "figure6.ruth"
MARY_TG = ROOT / "tests" / "fixtures" / "recordings" / "mary.TextGrid"
HUGE = "9" * 5000

BOMB = """<?xml version="1.0"?>
<!DOCTYPE lolz [
 <!ENTITY a "lol">
 <!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">
 <!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;">
 <!ENTITY d "&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;">
 <!ENTITY e "&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;">
 <!ENTITY f "&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;">
 <!ENTITY g "&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;">
 <!ENTITY h "&g;&g;&g;&g;&g;&g;&g;&g;&g;&g;">
 <!ENTITY i "&h;&h;&h;&h;&h;&h;&h;&h;&h;&h;">
]>
<ANNOTATION_DOCUMENT><HEADER/><TIME_ORDER/>
<TIER TIER_ID="words" LINGUISTIC_TYPE_REF="words"><ANNOTATION>&i;</ANNOTATION></TIER>
</ANNOTATION_DOCUMENT>
"""
XXE = """<?xml version="1.0"?>
<!DOCTYPE x [ <!ENTITY xxe SYSTEM "file:///etc/passwd"> ]>
<ANNOTATION_DOCUMENT><HEADER/><TIME_ORDER/>
<TIER TIER_ID="words" LINGUISTIC_TYPE_REF="words"><ANNOTATION>&xxe;</ANNOTATION></TIER>
</ANNOTATION_DOCUMENT>
"""


def ruth(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(list(argv))
    return code, out.getvalue(), err.getvalue()


def _eaf(time_value: str) -> str:
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<ANNOTATION_DOCUMENT>
<TIME_ORDER><TIME_SLOT TIME_SLOT_ID="ts1" TIME_VALUE="0"/>
<TIME_SLOT TIME_SLOT_ID="ts2" TIME_VALUE="{time_value}"/></TIME_ORDER>
</ANNOTATION_DOCUMENT>
"""


# -- XML --------------------------------------------------------------------------------

@pytest.mark.parametrize("text,named", [(BOMB, "'a'"), (XXE, "'xxe'")])
def test_entity_bomb_and_xxe_are_refused_at_once(tmp_path: Path, text: str, named: str) -> None:
    eaf = tmp_path / "hostile.eaf"
    eaf.write_text(text)
    out = tmp_path / "out" / "x.TextGrid"
    out.parent.mkdir()
    started = time.monotonic()
    code, _, err = ruth("convert", str(eaf), str(out))
    assert time.monotonic() - started < 5
    assert code == 2
    assert f"{eaf}:" in err and "declares an entity" in err and named in err
    assert "root:" not in err  # nothing of /etc/passwd
    assert list(out.parent.iterdir()) == []
    with pytest.raises(TierFormatError, match="refused, never expanded"):  # import and batch
        read_annotation(eaf)


# -- numbers ----------------------------------------------------------------------------

def test_huge_numbers_and_odd_digits_are_clean_errors(tmp_path: Path) -> None:
    assert spell_number(HUGE) == ["nine"] * 5000  # digit by digit, no int("9" * 5000)
    markup = tmp_path / "huge.ruth"
    markup.write_text(f'(({HUGE} ((accent "H*") (tone "L-L%"))))')
    code, _, err = ruth("check", str(markup))
    assert code == 2 and f"{markup}:1:3: word of 5000 characters" in err
    for value, what in ((HUGE, "too large"), ("\u00b3", "not a whole number"),
                        ("-5", "not a whole number"), ("1e3", "not a whole number")):
        eaf = tmp_path / "t.eaf"
        eaf.write_text(_eaf(value))
        with pytest.raises(TierFormatError, match=f"t.eaf:4: TIME_VALUE .* {what}"):
            load_eaf(eaf)
    grid = MARY_TG.read_text().replace("<exists>\n3\n", f"<exists>\n{HUGE}\n", 1)  # short form
    assert grid != MARY_TG.read_text()
    for text, what in ((grid, "too large"), (grid.replace(HUGE, "\u00b3"), "a whole number"),
                       (MARY_TG.read_text().replace("1.869687", "1e999", 1),
                        "not a finite number")):
        tg = tmp_path / "t.TextGrid"
        tg.write_text(text)
        code, _, err = ruth("convert", str(tg), str(tmp_path / "o.eaf"))
        assert code == 2 and f"{tg}:" in err and what in err, err
        assert not (tmp_path / "o.eaf").exists()


def test_align_text_with_a_huge_number_is_refused(tmp_path: Path) -> None:
    code, _, err = ruth("align", str(ROOT / "tests/fixtures/recordings/mary.wav"), "--text",
                        HUGE, "-o", str(tmp_path / "out"))
    assert code == 2 and "word of 5000 characters cannot be spoken" in err
    assert not (tmp_path / "out").exists()


# -- .ruthwb and recovery files ---------------------------------------------------------

def _document(tmp_path: Path, **changes: object) -> Path:
    from ruth_engine.markup.reader import read_markup

    path = tmp_path / "doc.ruthwb"
    data = json.loads(document_text(WorkbenchFile(read_markup(FIGURE6), Media()), path))
    data.update(changes)
    path.write_text(json.dumps(data))
    return path


@pytest.mark.parametrize("edit,message", [
    (lambda t: re.sub(r'"version": \d+', f'"version": {HUGE}', t, count=1),
     "not a number this workbench"),
    (lambda t: t.replace('"settings": {}', '"settings": ' + "[" * 100000 + "]" * 100000),
     "nested too deeply"),
    (lambda t: t.replace('"footage_offset_s": 0.0', '"footage_offset_s": Infinity'),
     "Infinity is not a number JSON allows"),
    (lambda t: t.replace('"footage_offset_s": 0.0', '"footage_offset_s": 1e308'),
     "expected seconds"),
    (lambda t: t.replace('"footage_offset_s": 0.0', '"footage_offset_s": NaN'),
     "NaN is not a number"),
    (lambda t: t.replace('"template": "ruth-coding"', '"template": "../../../../etc/passwd"'),
     "is not a corpus template; expected one of ruth-coding, tobi-only (a name, not a path)"),
    (lambda t: t.replace('"template": "ruth-coding"', '"template": "no-such-template"'),
     "'no-such-template' is not a corpus template"),
])
def test_hostile_workbench_documents_are_refused(tmp_path: Path, edit: object,
                                                 message: str) -> None:
    path = _document(tmp_path)
    text = path.read_text()
    changed = edit(text)  # type: ignore[operator]
    assert changed != text
    path.write_text(changed)
    with pytest.raises(DocumentFileError, match=str(path)) as caught:
        load_document(path)
    assert message in str(caught.value)


def test_a_state_folder_below_a_file_turns_autosave_off_with_a_warning(tmp_path: Path) -> None:
    (tmp_path / "file").write_text("")
    folder = tmp_path / "file" / "state"
    problem = state_dir_problem(folder)
    assert problem is not None and str(folder) in problem and "not autosaved" in problem
    saver = Autosaver(lambda: None, folder / "x.recovery.ruthwb")
    saver.clean()  # removing a recovery file there is no error
    saver._text = lambda: "changed"  # type: ignore[method-assign]
    assert saver.write_now() is False
    assert saver.failure is not None and "autosave failed" in saver.failure
    saver.discard()
    assert state_dir_problem(tmp_path / "fine") is None


@pytest.mark.festival
def test_the_workbench_starts_with_a_state_folder_below_a_file(tmp_path: Path) -> None:
    (tmp_path / "file").write_text("")
    shot = tmp_path / "shot.png"
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen",
               RUTH_WORKBENCH_STATE_DIR=str(tmp_path / "file" / "state"))
    run = subprocess.run([sys.executable, "-m", "workbench", "--screenshot", str(shot),
                          str(FIGURE6)], capture_output=True, text=True, timeout=300, env=env)
    assert run.returncode == 0, run.stderr
    assert "warning: the state folder" in run.stderr and "Traceback" not in run.stderr
    assert shot.stat().st_size > 10_000


def test_a_screenshot_of_a_bad_file_prints_the_reason(tmp_path: Path) -> None:
    bad = tmp_path / "bad.ruth"
    bad.write_text("((hello ((acc")
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen", RUTH_WORKBENCH_STATE_DIR=str(tmp_path))
    run = subprocess.run([sys.executable, "-m", "workbench", "--screenshot",
                          str(tmp_path / "x.png"), str(bad)], capture_output=True, text=True,
                         timeout=300, env=env)
    assert run.returncode == 2
    assert f"Cannot open {bad}:1:10: unclosed list" in run.stderr
    assert f"{bad}: {bad}" not in run.stderr  # the file named once


# -- messages ---------------------------------------------------------------------------

def test_a_missing_output_folder_is_named_as_given(tmp_path: Path) -> None:
    target = tmp_path / "no such folder" / "x.ruth"
    code, _, err = ruth("annotate", "Hello there.", "-o", str(target))
    assert code == 2
    assert err.strip() == f"ruth: error: cannot write {target}: the folder {target.parent} " \
                          "does not exist"
    assert ".part" not in err


def test_check_warns_about_an_attribute_one_edit_from_a_known_one(tmp_path: Path) -> None:
    path = tmp_path / "typo.ruth"
    path.write_text('((hello ((accent "H*") (acent "H*") (tnoe "L-") (tone "L-L%") '
                    '(gesture "wave"))))')
    code, _, err = ruth("check", str(path))
    assert code == 0
    assert f"{path}:1:24: unknown attribute 'acent'" in err and "did you mean 'accent'?" in err
    assert "'tnoe'" in err and "did you mean 'tone'?" in err
    assert "gesture" not in err  # an attribute of one's own, far from any known one


def test_errors_of_tier_content_name_the_file_once(tmp_path: Path) -> None:
    """A coding RUTH cannot read (no words tier; a label it does not know is only a note
    since the full ToBI inventory opens, docs/tiers.md) names its file once."""
    from ruth_engine.tiers.eaf import save_eaf
    from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier, TierSet

    path = tmp_path / "t.eaf"
    save_eaf(TierSet(0, 2, (IntervalTier("gesture", (Interval(0, 1, "beat"),
                                                     Interval(1, 2, "hold"))),
                            IntervalTier("hands", (Interval(0, 2, "rest"),)),
                            PointTier("tones", (Point(0.5, "Q*"),)))), path)
    with pytest.raises(TierFormatError) as caught:
        read_annotation(path)
    text = str(caught.value)
    assert text.startswith(f"{path}: ") and "'words'" in text and text.count(str(path)) == 1


# -- names and paths --------------------------------------------------------------------

@pytest.mark.parametrize("name", ["with space", 'with "quotes"', "$(touch PWNED)", "`touch PWNED`",
                                  "-leading-dash", "ünïcödé ✓", "new\nline", "semi;colon"])
def test_hostile_file_names_work(tmp_path: Path, name: str) -> None:
    folder = tmp_path / name
    folder.mkdir()
    markup, grid = folder / f"{name}.ruth", folder / f"{name}.TextGrid"
    markup.write_text(FIGURE6.read_text())
    grid.write_text(MARY_TG.read_text())
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        assert ruth("check", "--", str(markup))[0] == 0
        assert ruth("convert", str(grid), str(folder / f"{name}.eaf"))[0] == 0
        assert ruth("annotate", "Hello there.", "-o", str(folder / f"{name} out.ruth"))[0] == 0
    finally:
        os.chdir(cwd)
    assert load_eaf(folder / f"{name}.eaf").names
    assert not list(tmp_path.rglob("PWNED"))


def test_a_leading_dash_name_through_the_real_command(tmp_path: Path) -> None:
    (tmp_path / "-x.ruth").write_text(FIGURE6.read_text())
    run = subprocess.run([sys.executable, "-m", "ruth_engine", "check", "--", "-x.ruth"],
                         capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert run.returncode == 0 and "-x.ruth: OK" in run.stdout


def test_a_markup_file_too_large_to_read_quickly_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "big.ruth"
    path.write_text('((a ((accent "H*") (tone "L-L%"))))' + " " * 2_000_000)
    started = time.monotonic()
    code, _, err = ruth("check", str(path))
    assert code == 2 and f"{path}:1:1: the file has 2000035 bytes" in err
    assert time.monotonic() - started < 5


@pytest.mark.parametrize("value", ["1e15", "inf", "nan"])
def test_an_eaf_span_property_out_of_bounds_is_refused(tmp_path: Path, value: str) -> None:
    from ruth_engine.tiers.eaf import eaf_text
    from ruth_engine.tiers.textgrid import load_textgrid

    text = eaf_text(load_textgrid(MARY_TG), date="2026-01-01T00:00:00Z")
    head, _, rest = text.partition('<PROPERTY NAME="ruth:xmax">')
    eaf = tmp_path / "span.eaf"
    eaf.write_text(head + f'<PROPERTY NAME="ruth:xmax">{value}' + rest.partition("<")[1]
                   + rest.partition("<")[2])
    out = tmp_path / "out.TextGrid"
    code, _, err = ruth("convert", str(eaf), str(out))
    assert code == 2 and "property ruth:xmax" in err and not out.exists()


def test_render_refuses_a_schedule_too_long_to_render(tmp_path: Path) -> None:
    data = json.loads((ROOT / "tests/golden/schedule/figure6.kal.schedule.json").read_text())
    data["duration"] = 1e300  # any finite duration loads (docs/schedule-format.md)
    path = tmp_path / "long.json"
    path.write_text(json.dumps(data))
    code, _, err = ruth("render", str(path), "-o", str(tmp_path / "x.mp4"))
    assert code == 2 and "frames; a video is rendered up to that" in err
    assert list(tmp_path.iterdir()) == [path]


def test_a_tier_name_xml_cannot_hold_is_refused_before_writing(tmp_path: Path) -> None:
    """Found by `make fuzz`: a TextGrid tier named with ESC made an EAF that did not read back."""
    grid = tmp_path / "esc.TextGrid"
    grid.write_text(MARY_TG.read_text().replace('"phone"', '"pho\x1bne"', 1))
    out = tmp_path / "esc.eaf"
    code, _, err = ruth("convert", str(grid), str(out))
    assert code == 2 and "tier name 'pho\\x1bne' holds '\\x1b'" in err
    assert not out.exists()
