"""Atomic file output: a file is either written whole or not at all."""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


_FILE_MODE = 0o666 & ~_umask()  # what open() would have given the file


def atomic_write_bytes(path: str | Path, data: bytes) -> None:
    """Write ``data`` to a temporary file beside ``path``, then rename it into place."""
    target = Path(path)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part", dir=target.parent)
    except OSError as exc:  # named by the user's path, not the temporary one
        raise _named(exc, target) from None
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, _FILE_MODE)
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


class OutputPathError(OSError):
    """An output file that cannot be made where the user asked (bad input: exit 2)."""

    def __str__(self) -> str:
        return str(self.strerror)


def _named(exc: OSError, target: Path) -> OutputPathError:
    if not target.parent.is_dir():
        why = "is not a folder" if target.parent.exists() else "does not exist"
        return OutputPathError(exc.errno, f"cannot write {target}: the folder {target.parent} "
                               f"{why}")
    return OutputPathError(exc.errno, f"cannot write {target}: {exc.strerror}")


def atomic_write_text(path: str | Path, text: str) -> None:
    atomic_write_bytes(path, text.encode("utf-8"))


def write_files(folder: str | Path, files: dict[str, bytes]) -> None:
    """Write every file into ``folder`` or none: each atomically, and a partial set is
    removed again (with the folder, if this call made it)."""
    target = Path(folder)
    created = not target.exists()
    try:
        target.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputPathError(exc.errno, f"cannot make the output folder {target} "
                              f"({exc.strerror})") from None
    written: list[Path] = []
    try:
        for name, data in files.items():
            atomic_write_bytes(target / name, data)
            written.append(target / name)
    except BaseException:
        for path in written:
            path.unlink(missing_ok=True)
        if created:
            shutil.rmtree(target, ignore_errors=True)
        raise
