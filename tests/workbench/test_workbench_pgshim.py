"""pyqtgraph imported through workbench.qt (workbench.qt.pgshim): its Qt names are PySide6's,
and importing it no longer makes every Qt class at once."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PROBE = """
import PySide6.QtCore as C, PySide6.QtWidgets as W
import workbench.qt
import pyqtgraph as pg
made, listed = len(W.__dict__), len(dir(W))
assert made < listed / 2, f"{made} of {listed} QtWidgets classes made by the import"
assert pg.QtWidgets.QGraphicsObject is W.QGraphicsObject and pg.QtCore.Signal is C.Signal
assert "QGraphicsObject" in dir(pg.QtWidgets) and pg.Qt.QtVersion == C.__version__
assert pg.QtWidgets.QOpenGLWidget.__name__ == "QOpenGLWidget"  # pyqtgraph's own additions
item = pg.PlotDataItem([0.0, 1.0], [1.0, 0.0])  # its classes work as ever
assert item.getData()[1].tolist() == [1.0, 0.0]
print("ok")
"""


def test_pyqtgraph_takes_its_qt_names_from_pyside6_as_they_are_used() -> None:
    # a fresh interpreter: in this one pyqtgraph may be imported already
    env = dict(os.environ, PYTHONPATH=str(ROOT), QT_QPA_PLATFORM="offscreen")
    done = subprocess.run([sys.executable, "-c", PROBE], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.strip().endswith("ok")
