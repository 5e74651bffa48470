"""Autosave and recovery files (Qt-free).

After an edit, the document is written to a recovery file in the state folder once edits
pause for ``quiet_s`` seconds, and at least every ``max_s`` seconds while they go on; a
crash then loses at most the last few seconds. A clean exit (or a save) removes the file;
the next start offers any recovery file newer than the document it belongs to.

The folder: ``$RUTH_WORKBENCH_STATE_DIR``, else ``$XDG_STATE_HOME/ruth-workbench``, else
``~/.local/state/ruth-workbench``.
"""

from __future__ import annotations

import hashlib
import os
import time
from collections.abc import Callable
from pathlib import Path

from workbench.docfile import SUFFIX, WorkbenchFile, document_text, load_document
from ruth_engine.fileio import atomic_write_text

STATE_ENV = "RUTH_WORKBENCH_STATE_DIR"
QUIET_S = 1.0
MAX_S = 5.0
Snapshot = Callable[[], WorkbenchFile | None]
UNSAVED = "\0unsaved"  # a clean text no document has


def state_dir() -> Path:
    if folder := os.environ.get(STATE_ENV):
        return Path(folder)
    base = os.environ.get("XDG_STATE_HOME") or str(Path.home() / ".local" / "state")
    return Path(base) / "ruth-workbench"


def state_dir_problem(folder: Path | None = None) -> str | None:
    """Why the state folder cannot hold recovery files (autosave is then off), or None."""
    folder = folder or state_dir()
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / f".probe-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        return (f"the state folder {folder} cannot be used ({exc.strerror or exc}): edits "
                f"are not autosaved; set {STATE_ENV} to a writable folder")
    return None


def recovery_path(document: Path | None, folder: Path | None = None) -> Path:
    """The recovery file of ``document`` (one per document path; one for untitled)."""
    folder = folder or state_dir()
    if document is None:
        return folder / f"untitled.recovery{SUFFIX}"
    key = hashlib.sha1(str(document.resolve()).encode("utf-8")).hexdigest()[:12]
    return folder / f"{document.stem}-{key}.recovery{SUFFIX}"


def pending_recovery(document: Path | None, folder: Path | None = None) -> Path | None:
    """The recovery file to offer for ``document``: one newer than the document itself."""
    path = recovery_path(document, folder)
    try:
        mtime = path.stat().st_mtime
    except OSError:
        return None
    try:
        if document is not None and document.stat().st_mtime >= mtime:
            return None
    except OSError:
        pass  # the document is gone: its recovery is all there is
    return path


def read_recovery(path: Path) -> WorkbenchFile:
    return load_document(path)


def set_aside(path: Path) -> Path:
    """Keep a recovery file that cannot be read (truncated, from a newer workbench) under a
    name no document claims, beside where it was: ``NAME.unreadable-STAMP.ruthwb``. It is
    never deleted; the caller says where it went."""
    stamp = time.strftime("%Y%m%dT%H%M%S", time.localtime(path.stat().st_mtime))
    base = path.name[:-len(SUFFIX)] if path.name.endswith(SUFFIX) else path.name
    target = path.with_name(f"{base}.unreadable-{stamp}{SUFFIX}")
    n = 1
    while target.exists():
        n += 1
        target = path.with_name(f"{base}.unreadable-{stamp}-{n}{SUFFIX}")
    path.rename(target)
    return target


class Autosaver:
    """Writes ``snapshot()`` to ``target`` when it differs from the clean state.

    Call :meth:`changed` after each change and :meth:`poll` often (a timer); :meth:`clean`
    when the document was opened or saved; :meth:`discard` on a clean exit."""

    def __init__(self, snapshot: Snapshot, target: Path, clock: Callable[[], float] = time.monotonic,
                 quiet_s: float = QUIET_S, max_s: float = MAX_S) -> None:
        self._snapshot, self.target, self._clock = snapshot, target, clock
        self.quiet_s, self.max_s = quiet_s, max_s
        self._clean_text: object = None
        self._first: float | None = None  # first change not yet written
        self._last = 0.0
        self.writes = 0
        self.failure: str | None = None  # why the last write failed, if it did

    def _text(self) -> object:
        """What tells one version of the document from another (compared, never written):
        the document less the times of tiers that only follow Festival's speech (they come
        again from the markup; a new synthesis is not an edit). Values, not text: an edit
        of a long coding costs a comparison, not a serialisation."""
        doc = self._snapshot()
        if doc is None:
            return None
        tiers: object = doc.tiers
        if doc.tiers is not None and not doc.coded:
            tiers = tuple((t.name, type(t).__name__, tuple(i.label for i in t.items))
                          for t in doc.tiers.tiers)
        return (doc.markup.words, doc.media, tuple(sorted(doc.settings.items())),
                doc.recovery_of, tiers, doc.coded)

    def _file_text(self) -> str | None:
        doc = self._snapshot()
        return None if doc is None else document_text(doc, self.target)

    @property
    def pending(self) -> bool:
        return self._first is not None

    @property
    def modified(self) -> bool:
        """The document differs from what was last opened or saved."""
        return self._text() != self._clean_text

    def mark_unsaved(self) -> None:
        """Nothing of what is shown is saved anywhere (recovered edits of a document that
        has no file of its own): modified until saved or discarded."""
        self._clean_text = UNSAVED

    def clean(self, target: Path | None = None, remove: bool = True) -> None:
        """The document as it is now is saved (or freshly opened): nothing to recover.

        ``target``: the recovery file from now on (another document's recovery file
        stays, so that opening that document again offers its unsaved edits);
        ``remove=False`` keeps the file at ``target`` (it is on offer)."""
        if target is not None:
            self.target = target
        self._clean_text = self._text()
        self._first = None
        if remove:
            _remove(self.target)

    def changed(self) -> None:
        now = self._clock()
        if self._text() == self._clean_text:
            self._first = None
            return
        if self._first is None:
            self._first = now
        self._last = now

    def poll(self) -> bool:
        """Write the recovery file if an edit burst ended or went on too long."""
        if self._first is None:
            return False
        now = self._clock()
        if now - self._last < self.quiet_s and now - self._first < self.max_s:
            return False
        return self.write_now()

    def write_now(self) -> bool:
        text = self._text()
        self._first = None
        if text is None or text == self._clean_text:
            return False
        try:
            self.target.parent.mkdir(parents=True, exist_ok=True)
            atomic_write_text(self.target, self._file_text() or "")
        except OSError as exc:  # an unusable state folder: say so once, keep editing
            self.failure = (f"autosave failed: {self.target.parent} cannot hold the recovery "
                            f"file ({exc.strerror or exc}); set {STATE_ENV} to a writable "
                            "folder")
            return False
        self.failure = None
        self.writes += 1
        return True

    def discard(self) -> None:
        """The edits are thrown away (the user said so): the recovery file goes."""
        self._first = None
        _remove(self.target)


def _remove(path: Path) -> None:
    try:
        path.unlink(missing_ok=True)
    except OSError:
        pass  # a state folder that cannot be used (e.g. below a file) holds no recovery file
