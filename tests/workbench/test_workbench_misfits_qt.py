"""Words the fit check refuses, in the window (issue 10, item 1): recording mode offers to
go on; going on, each misfit word is outlined on the words tier (violet, dashed) with its
scores as the tooltip and listed with the problems as a warning; File ▸ Alignment… keeps
the language, aligner and choice in the document's settings."""

from __future__ import annotations

from pathlib import Path

from workbench import files
from workbench.alignchoice import FORCE_KEY, LANGUAGE_KEY, AlignChoice
from workbench.qt.aligndialog import AlignmentDialog, misfit_question
from workbench.qt.menus import FileActions
from workbench_fakes import figure6_markup
from misfit_fakes import MISFIT, MisfitAligner
from recording_fakes import recording_wav


def idle(qtbot, wb):  # type: ignore[no-untyped-def]
    return qtbot.waitSignal(wb.qdoc.busy, check_params_cb=lambda busy: not busy, timeout=10000)


def test_the_window_offers_to_go_on_and_marks_the_words(workbench, qtbot, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    wb = workbench
    wb.session.aligner = MisfitAligner()
    actions = FileActions(wb.window, wb.session, wb.qdoc)
    asked: list[str] = []
    actions.alignment.ask_go_on = lambda report, name: asked.append(
        misfit_question(report, name)) or True
    with idle(qtbot, wb):
        files.open_recording(wb.session, recording_wav(tmp_path), figure6_markup())
    qtbot.waitUntil(lambda: wb.document.loaded is not None, timeout=10000)  # after going on
    assert len(asked) == 1 and "word 3" in asked[0] and "86.0 worse" in asked[0]
    assert wb.session.settings[FORCE_KEY] is True
    qtbot.waitUntil(lambda: wb.window.timeline.tiers.vb.width() > 100)
    rows = wb.window.timeline.tier_rows
    boxes = [box for tier, box in rows.problem_boxes if tier == "words"]
    assert len(boxes) == 1
    word = wb.document.loaded.schedule.words[MISFIT]
    rect = boxes[0].rect()
    assert abs(rect.left() - word.start) < 1e-6 and abs(rect.right() - word.end) < 1e-6
    tip = boxes[0].toolTip()
    assert "the recording does not fit word 3" in tip and "-90.0 per frame" in tip
    snapshot = actions._snapshot()  # what Save writes: the choice is the document's
    assert snapshot is not None and snapshot.settings[FORCE_KEY] is True
    wb.window.grab().save(str(tmp_path / "misfits.png"))
    out = Path("/tmp/ruth-misfits.png")
    if out.parent.exists():
        wb.window.grab().save(str(out))
    actions.close()


def test_the_alignment_dialog_keeps_the_choice(workbench, qtbot, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    wb = workbench
    aligner = MisfitAligner()
    wb.session.aligner = aligner
    actions = FileActions(wb.window, wb.session, wb.qdoc)
    actions.alignment.ask_go_on = lambda report, name: False
    with idle(qtbot, wb):
        files.open_recording(wb.session, recording_wav(tmp_path), figure6_markup())
    assert wb.document.loaded is None  # refused, and the coder did not go on
    dialog = AlignmentDialog(wb.session.align_choice(), None, wb.window)
    assert dialog.language.currentText() == "English (America)" and dialog.language.count() > 50
    dialog.language.setCurrentText("German")
    dialog.force.setChecked(True)
    assert dialog.choice() == AlignChoice("German", None, True)
    with idle(qtbot, wb):
        actions.alignment.choose(dialog.choice())
    assert wb.session.settings[LANGUAGE_KEY] == "German"
    assert aligner.asked[-1] == {"language": "German", "force": True}
    assert wb.document.loaded is not None
    actions.close()


def test_a_document_aligns_in_its_templates_language(workbench, qtbot, tmp_path: Path,  # type: ignore[no-untyped-def]
                                                      monkeypatch) -> None:
    """A .ruthwb naming a corpus template whose language is German: opened in the window,
    its recording is aligned in German (the document's settings say nothing)."""
    import shutil

    import ruth_engine.tiers.template as template
    from workbench.docfile import RECORDING, Media, WorkbenchFile, save_document

    shipped = template.TEMPLATE_DIR
    mine = tmp_path / "templates"
    mine.mkdir()
    for toml in shipped.glob("*.toml"):
        shutil.copy(toml, mine / toml.name)
    text = (shipped / "ruth-coding.toml").read_text("utf-8").replace(
        'name = "ruth-coding"', 'name = "german-coding"\nlanguage = "German"')
    (mine / "german-coding.toml").write_text(text, "utf-8")
    monkeypatch.setattr(template, "TEMPLATE_DIR", mine)
    wb = workbench
    aligner = MisfitAligner()
    wb.session.aligner = aligner
    audio = recording_wav(tmp_path)
    doc = tmp_path / "take1.ruthwb"
    save_document(WorkbenchFile(figure6_markup(), Media(RECORDING, recording=audio,
                                                        template="german-coding"),
                                {FORCE_KEY: True}), doc)
    with idle(qtbot, wb):
        wb.session.open(doc)
    assert wb.document.template.language == "German"
    assert aligner.asked[-1] == {"language": "German", "force": True}
    assert wb.document.loaded is not None
