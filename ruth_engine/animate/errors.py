"""Errors of the animation layer, carrying the file and the key they concern."""

from __future__ import annotations

from ruth_engine.errors import RuthError


class AnimationConfigError(RuthError):
    """A coarticulation or jog file that cannot be read, or holds a bad key or value."""

    def __init__(self, source: str, key: str, message: str) -> None:
        self.source = source  # the file, or "<default coarticulation>" / "<default jogs>"
        self.key = key  # dotted key path, e.g. "visemes.PP.alpha" ("" for the whole file)
        self.message = message
        where = f"{source}: {key}" if key else source
        super().__init__(f"{where}: {message}")


class AnimationError(RuthError):
    """A schedule the animation cannot follow: an unknown viseme class or action code."""
