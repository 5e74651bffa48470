"""``ruth-workbench [FILE]``: the application, and ``--screenshot`` for tests and docs."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from ruth_engine.speech.voices import DEFAULT_VOICE, VOICES

if TYPE_CHECKING:
    from ruth_engine.live.synthesiser import FestivalSynthesiser
    from ruth_engine.speech.festival import FestivalProcess
    from workbench.qt.build import Workbench
    from workbench.qt.menus import FileActions

# A file that cannot be loaded is bad input, exit 2 as for every command (docs/hardening.md).
EXIT_OK, EXIT_LOAD_FAILED, EXIT_NO_DISPLAY, EXIT_TIMEOUT, EXIT_NO_GUI = 0, 2, 2, 3, 4
DESKTOP_ID = "ruth-workbench"  # the name of its .desktop file (workbench/data)
NO_GUI = """ruth-workbench: the workbench's Qt packages are not installed ({}).
The engine (`ruth`) works without them; for the workbench install the gui extra:
    pip install 'ruth-workbench[gui]'"""
SCREENSHOT_TIMEOUT_S = 120.0
NO_DISPLAY = """ruth-workbench: there is no display (DISPLAY and WAYLAND_DISPLAY are not set).
On a machine without one, run it inside a virtual X server:
    xvfb-run -a ruth-workbench [FILE]
    xvfb-run -a ruth-workbench --screenshot OUT.png [FILE]
(Debian: apt-get install xvfb xauth, or `make setup`.) For a screenshot with no X server at
all, QT_QPA_PLATFORM=offscreen ruth-workbench --screenshot OUT.png draws the face through EGL."""


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="ruth-workbench", description="RUTH Workbench: waveform, "
                                "pitch and tiers beside a live RUTH viewport.")
    p.add_argument("file", nargs="?", type=Path, help="RUTH markup (.ruth, synthesised with "
                   "Festival) or a schedule .json beside its audio; default: the bundled example")
    p.add_argument("--voice", default=DEFAULT_VOICE, choices=sorted(VOICES),
                   help=f"Festival voice for markup (default {DEFAULT_VOICE})")
    p.add_argument("--screenshot", metavar="OUT.png", type=Path,
                   help="load, draw the window once, save a screenshot and exit")
    p.add_argument("--at", type=float, default=0.0, metavar="SECONDS",
                   help="put the cursor here once loaded (default 0)")
    p.add_argument("--select", type=float, nargs=2, metavar=("FROM", "TO"),
                   help="select this span once loaded")
    p.add_argument("--size", default=(1440, 900), type=window_size, metavar="WxH",
                   help="window size in pixels (default 1440x900)")
    p.add_argument("--install-desktop", action="store_true",
                   help="install the .desktop file, the icon and the .ruthwb MIME type for "
                   "this user (under $XDG_DATA_HOME, default ~/.local/share) and exit")
    p.add_argument("--live", action="store_true",
                   help="a live RUTH in a window, driven by commands (what `ruth live` "
                   "opens; `ruth-workbench --live --help` for its options, docs/live.md)")
    p.add_argument("--export", metavar="OUT", type=Path,
                   help="open FILE as the window would (with the recording or the EAF's media "
                   "beside it), wait until it is loaded, write OUT (.TextGrid, .eaf, .ruth, "
                   ".json schedule or .ruthwb, by its extension) and exit")
    p.add_argument("--animate", choices=("rule", "coded"), default="rule",
                   help="drive the face by rule (RUTH's prediction, default) or as coded "
                   "(copy synthesis from the tiers)")
    p.add_argument("--measured", metavar="FILE", type=Path,
                   help="show measured face tracks under the tiers: an OpenFace CSV or the "
                   "measured.json of `ruth import-openface` (File > Import)")
    p.add_argument("--recover", action="store_true",
                   help="take the autosaved edits of FILE at once, if there are any newer "
                   "than it (otherwise a banner offers them)")
    # Test hooks (the kill -9 recovery test): an edit once loaded, the markup at exit.
    p.add_argument("--test-edit", metavar="INDEX:NAME=VALUE", type=test_edit,
                   help=argparse.SUPPRESS)
    p.add_argument("--test-markup-out", metavar="FILE", type=Path, help=argparse.SUPPRESS)
    # ... and a recording opened with a typed transcript (an untitled recording).
    p.add_argument("--test-transcript", metavar="TEXT", help=argparse.SUPPRESS)
    return p


def test_edit(text: str) -> tuple[int, str, str | None]:
    """``3:accent=H*`` sets word 3's accent; ``3:accent=`` removes it."""
    try:
        index, rest = text.split(":", 1)
        name, value = rest.split("=", 1)
        return int(index), name, value or None
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected INDEX:NAME=VALUE, not {text!r}")


def window_size(text: str) -> tuple[int, int]:
    try:
        width, height = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT, e.g. 1440x900, not {text!r}")
    if width < 320 or height < 240:
        raise argparse.ArgumentTypeError(f"{text} is smaller than 320x240")
    return width, height


def has_display() -> bool:
    platform = os.environ.get("QT_QPA_PLATFORM", "")
    if platform and not platform.startswith(("xcb", "wayland")):
        return True  # offscreen, minimal, eglfs, ...: Qt needs no display server
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def main(argv: Sequence[str] | None = None) -> int:
    given = list(sys.argv[1:] if argv is None else argv)
    if "--live" in given:  # a live RUTH in a window: what `ruth live` hands over to
        from workbench.qt.live import main as live_main

        given.remove("--live")
        return live_main(given)
    args = build_parser().parse_args(argv)
    if args.install_desktop:
        from workbench.desktop import install_desktop

        for path in install_desktop():
            print(f"installed {path}")
        return EXIT_OK
    if not has_display():
        print(NO_DISPLAY, file=sys.stderr)
        return EXIT_NO_DISPLAY
    festival = early_festival(args)  # loads its voice (0.2-0.4 s) while Python imports Qt
    synthesiser = early_synthesiser(args, festival)  # and speaks the file meanwhile
    try:
        from PySide6.QtGui import QGuiApplication
        from PySide6.QtWidgets import QApplication
    except ImportError as exc:
        if synthesiser is not None:
            synthesiser.close()
        print(NO_GUI.format(exc), file=sys.stderr)
        return EXIT_NO_GUI

    from workbench.qt.viewport import request_gl_format

    request_gl_format()
    app = QApplication.instance() or QApplication(sys.argv[:1])
    from workbench.qt.settings import APPLICATION, DOMAIN, ORGANISATION

    app.setOrganizationName(ORGANISATION)
    app.setOrganizationDomain(DOMAIN)
    app.setApplicationName(APPLICATION)
    QGuiApplication.setDesktopFileName(DESKTOP_ID)
    from PySide6.QtCore import QTimer

    # The version (importlib.metadata, 40 ms) once the event loop runs: while the window
    # waits for Festival's answer, not before it is built.
    QTimer.singleShot(0, lambda: app.setApplicationVersion(version()))
    return run(args, synthesiser)


def version() -> str:
    from ruth_engine import __version__

    return __version__


# What is opened with Festival: markup, and a saved workbench document (which may hold it).
SPOKEN_SUFFIXES = (".ruth", ".ruthwb")


def early_festival(args: argparse.Namespace) -> FestivalProcess | None:
    """Festival started now, with the voice selected, where the file opened is spoken by
    it (markup, the bundled example); None for a schedule, a recording or an EAF."""
    if args.test_transcript is not None:
        return None
    if args.file is not None and args.file.suffix.lower() not in SPOKEN_SUFFIXES:
        return None
    from ruth_engine.speech.early import started_festival

    return started_festival(args.voice)  # None where it cannot: said in the window later


def early_synthesiser(args: argparse.Namespace,
                      festival: FestivalProcess | None) -> FestivalSynthesiser | None:
    """The synthesiser on the early Festival; for markup (or the bundled example) it
    already synthesises the file, on a thread, while Qt is imported and the window built
    (the window's first request then finds the speech made)."""
    if festival is None:
        return None
    # (imported here, not on the thread: two threads importing one graph of modules could
    # meet a module half made)
    from ruth_engine.live.synthesiser import FestivalSynthesiser
    from ruth_engine.markup.reader import read_markup
    from workbench.session import bundled_example

    synthesiser = FestivalSynthesiser(args.voice, festival)
    path = args.file or bundled_example()
    if path.suffix.lower() == ".ruth":
        synthesiser.prefetch(lambda: read_markup(path))
    return synthesiser


def run(args: argparse.Namespace, synthesiser: FestivalSynthesiser | None = None) -> int:
    from PySide6.QtWidgets import QApplication

    from ruth_engine.live.synthesiser import FestivalSynthesiser
    from workbench.qt.build import build_workbench
    from workbench.qt.menus import FileActions
    from workbench.qt.screenshot import arrange_screenshot, when_loaded
    from workbench.qt.settings import restore_window
    from workbench.session import bundled_example

    wb = build_workbench(args.voice, synthesiser or FestivalSynthesiser(args.voice))
    wb.document.set_animate(args.animate)
    file_actions = FileActions(wb.window, wb.session, wb.qdoc)
    file_actions.recovery_offered.connect(lambda path: offered(file_actions, path, args.recover))
    wb.window.resize(*args.size)
    if args.screenshot is None and args.export is None:  # screenshots: the default layout
        restore_window(wb.window)
    if args.export is None:
        wb.window.show()
    code = [EXIT_OK]

    def done(result: int) -> None:
        code[0] = result
        file_actions.ask_on_close = False  # no question when the program ends by itself
        QApplication.quit()  # (Qt 6 closes the windows first: the question would block)
    warn_state_dir(wb)
    if args.test_transcript is not None and args.file is not None:
        from ruth_engine.align.text import text_markup
        from workbench.files import open_recording

        open_recording(wb.session, args.file, text_markup(args.test_transcript, "<typed>"),
                       plain=True)
    else:
        wb.document.place_when_loaded(args.at)
        wb.session.open(args.file or bundled_example())
    if args.measured is not None:
        file_actions.measured.load(args.measured)
    if args.export is not None:
        arrange_export(wb, file_actions, args.export, done)
    elif args.screenshot is not None:
        arrange_screenshot(wb, args.screenshot, args.at, args.select, SCREENSHOT_TIMEOUT_S, done)
    else:
        when_loaded(wb, lambda ok: loaded(wb, args, ok))
    try:
        QApplication.exec()
    finally:
        if args.test_markup_out is not None and wb.document.markup is not None:
            from ruth_engine.markup.writer import format_markup

            args.test_markup_out.write_text(format_markup(wb.document.markup), "utf-8")
        file_actions.close()
        wb.close()
    return code[0]


def arrange_export(wb: Workbench, file_actions: FileActions, out: Path,
                   done: Callable[[int], None]) -> None:
    """``--export OUT``: once FILE is loaded, write OUT and end (1 if either failed, 3 if
    nothing came within SCREENSHOT_TIMEOUT_S)."""
    from PySide6.QtCore import QTimer

    from workbench.qt.screenshot import when_loaded

    status: list[str] = []
    wb.qdoc.status.connect(status.append)
    timer = QTimer(wb.window)
    timer.setSingleShot(True)

    def give_up() -> None:
        print(f"ruth-workbench: nothing loaded within {SCREENSHOT_TIMEOUT_S:.0f} s",
              file=sys.stderr)
        done(EXIT_TIMEOUT)
    timer.timeout.connect(give_up)
    timer.start(int(SCREENSHOT_TIMEOUT_S * 1000))

    def loaded(ok: bool) -> None:
        timer.stop()
        tiers_only = out.suffix.lower() in (".textgrid", ".eaf") and wb.document.tiers is not None
        if not ok and not tiers_only:
            print(f"ruth-workbench: {status[-1] if status else 'loading failed'}",
                  file=sys.stderr)
            done(EXIT_LOAD_FAILED)
            return
        if not ok:  # the tiers are there as the window shows them, without speech
            why = status[-1] if status else "the annotation has problems (below)"
            print(f"ruth-workbench: warning: no speech ({why}); the tiers are written as they "
                  "are", file=sys.stderr)
        problems = wb.document.problems
        for problem in problems:
            print(f"ruth-workbench: problem: {problem.where()}: {problem.message}",
                  file=sys.stderr)
        written = file_actions.save_copy(out) if out.suffix.lower() == ".ruthwb" \
            else file_actions.export_file(out)
        if not written:
            print(f"ruth-workbench: {status[-1] if status else 'not exported'}", file=sys.stderr)
            done(EXIT_LOAD_FAILED)
            return
        print(f"exported: {out} ({wb.document.times})", flush=True)
        done(EXIT_OK)
    when_loaded(wb, loaded)


def warn_state_dir(wb: Workbench) -> None:
    """A state folder that cannot be used turns autosave off, with a warning: never a crash."""
    from workbench.autosave import state_dir_problem

    from PySide6.QtWidgets import QLabel

    problem = state_dir_problem()
    if problem is not None:
        print(f"ruth-workbench: warning: {problem}", file=sys.stderr, flush=True)
        wb.session.document.status_changed.emit(f"Warning: {problem}")
        label = QLabel("⚠ autosave off: the state folder cannot be used")  # stays in view
        label.setToolTip(problem)
        label.setStyleSheet("color: #a04000")
        wb.window.statusBar().addPermanentWidget(label)


def offered(file_actions: FileActions, path: Path, take: bool) -> None:
    taken = file_actions.offer is None  # an untitled recording's, taken at once
    print(f"ruth-workbench: unsaved edits were autosaved to {path}; "
          + ("recovering them" if take or taken else "the window offers to recover them"),
          flush=True)
    if take:
        file_actions.recover()


def loaded(wb: Workbench, args: argparse.Namespace, ok: bool) -> None:
    from workbench.files import with_attribute
    from workbench.qt.screenshot import place

    if not ok:
        return
    place(wb, args.at, args.select)
    markup = wb.document.markup
    if args.test_edit is not None and markup is not None:
        index, name, value = args.test_edit
        edited = with_attribute(markup, index, name, value)
        if not test_edit_tiers(wb, index, name, value):
            wb.document.set_markup(edited)  # a document without tiers to edit
        wb.session.resynthesise(wb.document.markup if wb.document.markup != markup else edited)
        print(f"ruth-workbench: test edit {index}:{name}={value or ''}", flush=True)


def test_edit_tiers(wb: Workbench, index: int, name: str, value: str | None) -> bool:
    """An accent added through the document's edit commands, where it has them."""
    edit = getattr(wb.document, "edit", None)
    if edit is None or name != "accent" or value is None or wb.document.loaded is None:
        return False
    import importlib

    edits = importlib.import_module("workbench.edits")
    word = wb.document.loaded.schedule.words[index]
    point = edits.AddPoint("tones", round((word.start + word.end) / 2, 3), value)
    return bool(edit(point))
