"""``ruth-workbench --install-desktop``: the workbench as a desktop application for this user.

Installs, under ``$XDG_DATA_HOME`` (default ``~/.local/share``), the freedesktop.org files a
desktop needs: ``applications/ruth-workbench.desktop`` (its ``Exec`` the installed
``ruth-workbench``), ``icons/hicolor/scalable/apps/ruth-workbench.svg`` and
``mime/packages/ruth-workbench.xml`` (the ``.ruthwb`` and ``.ruth`` types), then refreshes the
desktop and MIME databases where their tools are installed. Qt-free; ``make setup`` runs it.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from importlib import resources
from pathlib import Path

from ruth_engine.fileio import atomic_write_text

DESKTOP_ID = "ruth-workbench"


def data_home() -> Path:
    return Path(os.environ.get("XDG_DATA_HOME") or Path.home() / ".local" / "share")


def _data(name: str) -> str:
    return resources.files("workbench").joinpath("data", name).read_text("utf-8")


def executable() -> str:
    """The ruth-workbench beside this Python (a venv's bin/), else the one on PATH."""
    beside = Path(sys.executable).with_name(DESKTOP_ID)
    return str(beside) if beside.exists() else (shutil.which(DESKTOP_ID) or DESKTOP_ID)


def desktop_entry(exe: str) -> str:
    quoted = '"' + exe.replace("\\", "\\\\").replace('"', '\\"') + '"' if " " in exe else exe
    return _data("ruth-workbench.desktop").replace("Exec=ruth-workbench", f"Exec={quoted}")


def install_desktop(home: Path | None = None) -> list[Path]:
    """Write the three files (atomically) and refresh the databases; the files written."""
    home = home or data_home()
    files = {
        home / "applications" / f"{DESKTOP_ID}.desktop": desktop_entry(executable()),
        home / "icons" / "hicolor" / "scalable" / "apps" / f"{DESKTOP_ID}.svg":
            _data("ruth-workbench.svg"),
        home / "mime" / "packages" / f"{DESKTOP_ID}.xml": _data("ruth-workbench-mime.xml"),
    }
    for path, text in files.items():
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_text(path, text)
    _refresh(["update-mime-database", str(home / "mime")])
    _refresh(["update-desktop-database", str(home / "applications")])
    return list(files)


def _refresh(command: list[str]) -> None:
    if shutil.which(command[0]):
        subprocess.run(command, check=False, capture_output=True, timeout=60)
