"""The exporters' and importers' errors (CLI exit code 2: bad input or settings)."""

from __future__ import annotations

from ruth_engine.errors import RuthError


class ExportError(RuthError):
    """A schedule or a setting an exporter cannot use (an unknown format, a bad frame rate...)."""


class ImportRefused(RuthError):
    """An input file holds what RUTH cannot represent; the message names each element and line.
    ``places`` holds the (line, column) of each refusal, 1-based, where the importer knows it."""

    def __init__(self, message: str, places: tuple[tuple[int, int], ...] = ()) -> None:
        super().__init__(message)
        self.places = places
