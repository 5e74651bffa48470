"""RUTH engine: annotated text to speech and a timed facial-animation schedule.

The GUI-free core of RUTH Workbench. It never imports Qt; only ``ruth_engine.render``
imports OpenGL. Pipeline (each arrow a pure function in its own module):

    markup -> timed utterance -> animation schedule -> face parameters(t) -> frame
"""

def __getattr__(name: str) -> str:
    """``__version__``, read from the installed metadata when first asked for (importing
    ``importlib.metadata`` costs 0.1 s: not on the way to Festival's start)."""
    if name != "__version__":
        raise AttributeError(f"module 'ruth_engine' has no attribute {name!r}")
    from importlib import metadata

    try:
        version = metadata.version("ruth-workbench")  # written once, in pyproject.toml
    except metadata.PackageNotFoundError:  # run from a source tree that was never installed
        version = "0+unknown"
    globals()["__version__"] = version
    return version
