"""RUTH engine: annotated text to speech and a timed facial-animation schedule.

The GUI-free core of RUTH Workbench. It never imports Qt; only ``ruth_engine.render``
imports OpenGL. Pipeline (each arrow a pure function in its own module):

    markup -> timed utterance -> animation schedule -> face parameters(t) -> frame
"""

from importlib import metadata

try:
    __version__ = metadata.version("ruth-workbench")  # written once, in pyproject.toml
except metadata.PackageNotFoundError:  # run from a source tree that was never installed
    __version__ = "0+unknown"
