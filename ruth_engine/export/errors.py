"""The exporters' and importers' errors (CLI exit code 2: bad input or settings)."""

from __future__ import annotations

from ruth_engine.errors import RuthError


class ExportError(RuthError):
    """A schedule or a setting an exporter cannot use (an unknown format, a bad frame rate...)."""


class ImportRefused(RuthError):
    """An input file holds what RUTH cannot represent; the message names each element and line."""
