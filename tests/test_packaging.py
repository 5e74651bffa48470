"""The wheel, installed (not editable) into a fresh venv outside the source tree, works.

The fresh venv gets its dependencies from this venv's site-packages through a .pth line
(a path line adds a folder without running that folder's .pth files, so this venv's
editable install of the project stays invisible): what runs is the wheel's copy alone.
"""

from __future__ import annotations

import os
import subprocess
import sys
import sysconfig
import venv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def run(*command: str | Path, cwd: Path, env: dict[str, str] | None = None,
        timeout: float = 300) -> subprocess.CompletedProcess[str]:
    if env is None:  # never this tree's PYTHONPATH: the wheel's copy must be what runs
        env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    return subprocess.run([str(c) for c in command], cwd=cwd, capture_output=True, text=True,
                          timeout=timeout, env=env)


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """bin/ of a fresh venv with the wheel installed."""
    top = tmp_path_factory.mktemp("wheel")
    built = run(sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
                "-w", top / "dist", ROOT, cwd=top)
    assert built.returncode == 0, built.stderr
    (wheel,) = (top / "dist").glob("ruth_workbench-*.whl")
    venv.EnvBuilder(with_pip=False).create(top / "venv")
    site = Path(sysconfig.get_path("purelib", vars={"base": str(top / "venv"),
                                                     "platbase": str(top / "venv")}))
    (site / "deps.pth").write_text(sysconfig.get_path("purelib") + "\n")
    python = top / "venv" / "bin" / "python"
    done = run(python, "-m", "pip", "install", "--no-deps", "--no-index", wheel, cwd=top)
    if done.returncode != 0 and "No module named pip" in done.stderr:  # venv without pip
        done = run(sys.executable, "-m", "pip", "--python", python, "install", "--no-deps",
                   "--no-index", wheel, cwd=top)
    assert done.returncode == 0, done.stderr
    return top / "venv" / "bin"


def clean_env(home: Path) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env.update(HOME=str(home), XDG_DATA_HOME=str(home / "share"),
               XDG_CONFIG_HOME=str(home / "config"), XDG_STATE_HOME=str(home / "state"))
    return env


def test_the_wheel_holds_the_templates_the_example_and_the_licence(installed: Path) -> None:
    python = installed / "python"
    code = ("import ruth_engine, workbench, importlib.metadata as m; "
            "print(ruth_engine.__file__); print(workbench.__file__); "
            "print(m.version('ruth-workbench'), ruth_engine.__version__); "
            "print(m.metadata('ruth-workbench')['License-Expression'])")
    done = run(python, "-c", code, cwd=installed)
    assert done.returncode == 0, done.stderr
    engine, bench, versions, licence = done.stdout.splitlines()
    assert str(ROOT) not in engine and str(ROOT) not in bench  # the wheel's copy, not ours
    wheel_version, runtime_version = versions.split()
    assert wheel_version == runtime_version != "0+unknown"
    assert licence == "GPL-3.0-or-later"


def test_ruth_template_works_from_the_wheel(installed: Path, tmp_path: Path) -> None:
    wav = tmp_path / "take.wav"
    import numpy as np
    import soundfile

    soundfile.write(wav, np.zeros(16000, dtype=np.float32), 16000)
    done = run(installed / "ruth", "template", "ruth-coding", wav, "-o", tmp_path / "take.eaf",
               "--text", "hello there", cwd=tmp_path, env=clean_env(tmp_path))
    assert done.returncode == 0, done.stderr
    assert "TIER_ID=\"brow\"" in (tmp_path / "take.eaf").read_text("utf-8")
    listed = run(installed / "ruth", "template", "no-such-scheme", wav, "-o",
                 tmp_path / "x.eaf", cwd=tmp_path, env=clean_env(tmp_path))
    assert listed.returncode == 2 and "ruth-coding" in listed.stderr  # the shipped ones


def test_the_workbench_opens_its_example_from_the_wheel(installed: Path, tmp_path: Path) -> None:
    env = clean_env(tmp_path)
    env["QT_QPA_PLATFORM"] = "offscreen"  # the screenshot draws the face through EGL
    shot = tmp_path / "shot.png"
    done = run(installed / "ruth-workbench", "--screenshot", shot, "--at", "1.9", cwd=tmp_path,
               env=env, timeout=240)
    assert done.returncode == 0, done.stdout + done.stderr
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and shot.stat().st_size > 20_000


def test_install_desktop_gives_valid_freedesktop_files(installed: Path, tmp_path: Path) -> None:
    env = clean_env(tmp_path)
    done = run(installed / "ruth-workbench", "--install-desktop", cwd=tmp_path, env=env)
    assert done.returncode == 0, done.stderr
    share = tmp_path / "share"
    entry = share / "applications" / "ruth-workbench.desktop"
    assert f"Exec={installed / 'ruth-workbench'} %f" in entry.read_text("utf-8")
    assert (share / "icons" / "hicolor" / "scalable" / "apps" / "ruth-workbench.svg").exists()
    validated = run("desktop-file-validate", entry, cwd=tmp_path)
    assert validated.returncode == 0, validated.stdout + validated.stderr
    # shared-mime-info compiled our type: a .ruthwb file is application/x-ruth-workbench
    globs = (share / "mime" / "globs2").read_text("utf-8")
    assert "application/x-ruth-workbench:*.ruthwb" in globs


def test_the_engine_installs_without_the_gui_packages() -> None:
    """pyproject: Qt and pyqtgraph only in the gui extra."""
    import tomllib

    project = tomllib.loads((ROOT / "pyproject.toml").read_text("utf-8"))["project"]
    core = " ".join(project["dependencies"]).lower()
    assert "pyside6" not in core and "pyqtgraph" not in core
    gui = " ".join(project["optional-dependencies"]["gui"]).lower()
    assert "pyside6-essentials" in gui and "pyqtgraph" in gui
    assert "ruth-workbench" in project["gui-scripts"]
