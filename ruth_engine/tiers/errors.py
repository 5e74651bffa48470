"""Errors of the tier layer; both are bad input at the command line (exit 2)."""

from __future__ import annotations

from ruth_engine.errors import RuthError


class TierError(RuthError):
    """Tiers that break the model's invariants, or cannot be turned into markup."""


class TierFormatError(TierError):
    """A TextGrid, EAF or template file that cannot be read or written.

    The message starts ``FILE:LINE:`` where the line is known, and says what was expected.
    """

    def __init__(self, source: str, message: str, line: int | None = None) -> None:
        self.source = source
        self.line = line
        self.detail = message
        where = f"{source}:{line}" if line is not None else source
        super().__init__(f"{where}: {message}")
