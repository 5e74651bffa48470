"""File ▸ Alignment…: how recording mode aligns (the recording's language, the aligner,
going on with words that do not fit), saved in the document's settings
(``workbench.alignchoice``); and the question asked when the fit check refuses words."""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import QObject, QTimer
from PySide6.QtGui import QAction
from PySide6.QtWidgets import (QCheckBox, QComboBox, QDialog, QDialogButtonBox, QFormLayout,
                               QLabel, QMenu, QMessageBox, QWidget)

from ruth_engine.align.fit import FitReport
from ruth_engine.align.languages import ENGLISH
from workbench.alignchoice import FORCE_KEY, AlignChoice, language_names, set_alignment
from workbench.docfile import RECORDING
from workbench.qt.model import QtDocument
from workbench.session import Session

AUTOMATIC = "by language (pocketsphinx for English, else Praat)"
ALIGNER_ITEMS = ((None, AUTOMATIC), ("sphinx", "pocketsphinx (English only, with the fit check)"),
                 ("praat", "Praat's eSpeak aligner (any language)"))


class AlignmentDialog(QDialog):
    def __init__(self, choice: AlignChoice, from_template: str | None = None,
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Alignment")
        self.language = QComboBox()
        self.language.addItems(language_names())  # ruth align --languages
        self.language.setCurrentText(choice.language or ENGLISH)
        self.aligner = QComboBox()
        for value, text in ALIGNER_ITEMS:
            self.aligner.addItem(text, value)
        self.aligner.setCurrentIndex(next(i for i, (v, _) in enumerate(ALIGNER_ITEMS)
                                          if v == choice.aligner))
        self.force = QCheckBox("Go on with words that do not fit the recording "
                               "(marked on the words tier)")
        self.force.setChecked(choice.force)
        form = QFormLayout(self)
        form.addRow(QLabel("How the recording is aligned with its words; saved with the "
                           "document" + (f" (its template says {from_template})"
                                         if from_template else "")))
        form.addRow("Language", self.language)
        form.addRow("Aligner", self.aligner)
        form.addRow(self.force)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok
                                   | QDialogButtonBox.StandardButton.Cancel)
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        form.addRow(buttons)

    def choice(self) -> AlignChoice:
        language = self.language.currentText()
        aligner = self.aligner.currentData()
        return AlignChoice(None if language == ENGLISH else language,
                           aligner if isinstance(aligner, str) else None,
                           self.force.isChecked())


def misfit_question(report: FitReport, recording: str) -> str:
    """The question put when the fit check refuses words: which, where, and the scores."""
    lines = [f"Some of the words do not fit {recording}:"]
    lines += [f"• {p}" for p in report.problems[:8]]
    if len(report.problems) > 8:
        lines.append(f"• … and {len(report.problems) - 8} more")
    lines.append("")
    lines.append("Go on with these words aligned all the same? Each is marked on the words "
                 "tier (and in the schedule) with its scores; File ▸ Alignment… changes "
                 "this again.")
    return "\n".join(lines)


def ask_go_on(parent: QWidget, report: FitReport, recording: str) -> bool:
    answer = QMessageBox.question(parent, "Words that do not fit",
                                  misfit_question(report, recording),
                                  QMessageBox.StandardButton.Yes | QMessageBox.StandardButton.No,
                                  QMessageBox.StandardButton.No)
    return answer == QMessageBox.StandardButton.Yes


class AlignmentActions(QObject):
    """File ▸ Alignment…, and the offer to go on when the fit check refuses words (asked
    once per refusal, through ``ask_go_on``, which tests replace)."""

    def __init__(self, window: QWidget, session: Session, qdoc: QtDocument,
                 add: Callable[..., QAction], menu: QMenu, changed: Callable[[], None]) -> None:
        super().__init__(window)
        self.window, self.session, self._changed = window, session, changed
        add(menu, "alignment", "Alignment…", self.dialog)
        self.ask_go_on: Callable[[FitReport, str], bool] = \
            lambda report, name: ask_go_on(self.window, report, name)
        self._asked: FitReport | None = None
        qdoc.busy.connect(self._after_speech)

    def dialog(self) -> None:
        template = self.session.document.template
        dialog = AlignmentDialog(self.session.align_choice(), template.language, self.window)
        if dialog.exec() == QDialog.DialogCode.Accepted:
            self.choose(dialog.choice())

    def choose(self, choice: AlignChoice) -> int | None:
        """Keep ``choice`` in the document's settings; align again in recording mode."""
        set_alignment(self.session.settings, choice)
        return self._again()

    def _again(self) -> int | None:
        self._changed()
        if self.session.media.mode == RECORDING and self.session.recording is not None:
            return self.session.resynthesise()
        return None

    def _after_speech(self, busy: bool) -> None:
        source = self.session.recording
        if busy or source is None or self.session.media.mode != RECORDING:
            return
        report = source.refusal  # the latest job's, set before its reply came
        if report is None or report is self._asked or self.session.align_choice().force:
            return
        self._asked = report
        name = source.path.name
        QTimer.singleShot(0, lambda: self._offer(report, name))

    def _offer(self, report: FitReport, name: str) -> None:
        if self.ask_go_on(report, name):
            self.session.settings[FORCE_KEY] = True
            self._again()
