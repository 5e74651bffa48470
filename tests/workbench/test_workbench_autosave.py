"""Autosave without Qt: a recovery file once an edit burst ends (or after MAX_S of
edits), none for an unedited document, removed on save and on a clean exit, offered only
when newer than the document; the folder from the environment."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from ruth_engine.markup.model import Markup
from workbench import files
from workbench.autosave import (STATE_ENV, Autosaver, pending_recovery, read_recovery,
                                recovery_path, state_dir)
from workbench.docfile import WorkbenchFile
from workbench_fakes import EXAMPLE, figure6_markup


class Clock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def edited(markup: Markup, accent: str) -> Markup:
    return files.with_attribute(markup, 3, "accent", accent)


@pytest.fixture
def setup(tmp_path: Path) -> tuple[Autosaver, Clock, list[Markup]]:
    state: list[Markup] = [figure6_markup()]
    clock = Clock()
    saver = Autosaver(lambda: WorkbenchFile(state[0], recovery_of=EXAMPLE),
                      recovery_path(EXAMPLE, tmp_path), clock)
    saver.clean()
    return saver, clock, state


def test_an_edit_burst_is_written_once_it_ends(setup: tuple[Autosaver, Clock, list[Markup]]) -> None:
    saver, clock, state = setup
    for accent in ("H*", "L*", "H*"):
        state[0] = edited(figure6_markup(), accent)
        saver.changed()
        clock.now += 0.4
        assert not saver.poll() and not saver.target.exists()  # still editing
    clock.now += 0.7
    assert saver.poll() and saver.writes == 1
    recovered = read_recovery(saver.target)
    assert recovered.markup == state[0] and recovered.recovery_of == EXAMPLE.resolve()
    assert not saver.poll()  # nothing new


def test_edits_that_go_on_are_written_every_few_seconds(setup: tuple[Autosaver, Clock, list[Markup]]) -> None:
    saver, clock, state = setup
    for n in range(20):
        state[0] = edited(figure6_markup(), "H*" if n % 2 else "L*")
        saver.changed()
        clock.now += 0.5
        saver.poll()
    assert saver.writes == 2  # at 5 s and 10 s of continuous editing


def test_an_undone_edit_or_a_save_leaves_no_recovery_file(setup: tuple[Autosaver, Clock, list[Markup]]) -> None:
    saver, clock, state = setup
    state[0] = edited(figure6_markup(), "H*")
    saver.changed()
    state[0] = figure6_markup()  # back as opened
    saver.changed()
    clock.now += 5
    assert not saver.poll() and not saver.target.exists()
    state[0] = edited(figure6_markup(), "H*")
    saver.changed()
    assert saver.write_now() and saver.target.exists()
    saver.clean()  # saved
    assert not saver.target.exists()
    saver.changed()
    saver.discard()  # clean exit
    assert not saver.target.exists() and not saver.pending


def test_recovery_is_offered_only_when_newer_than_the_document(tmp_path: Path) -> None:
    doc = tmp_path / "fig6.ruth"
    doc.write_text(EXAMPLE.read_text("utf-8"), "utf-8")
    recovery = recovery_path(doc, tmp_path / "state")
    assert pending_recovery(doc, tmp_path / "state") is None
    recovery.parent.mkdir()
    recovery.write_text("{}", "utf-8")
    os.utime(doc, (1000, 1000))
    assert pending_recovery(doc, tmp_path / "state") == recovery
    os.utime(recovery, (900, 900))  # the document was saved after the autosave
    assert pending_recovery(doc, tmp_path / "state") is None
    assert recovery_path(doc, tmp_path) != recovery_path(tmp_path / "b" / "fig6.ruth", tmp_path)


def test_the_state_folder_comes_from_the_environment(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setenv(STATE_ENV, str(tmp_path / "s"))
    assert state_dir() == tmp_path / "s"
    monkeypatch.delenv(STATE_ENV)
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "xdg"))
    assert state_dir() == tmp_path / "xdg" / "ruth-workbench"
