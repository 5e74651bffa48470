"""Errors of recorded-speech alignment."""

from __future__ import annotations

from ruth_engine.errors import RuthError


class AlignmentError(RuthError):
    """A transcript that does not fit its recording, or a recording that cannot be aligned.

    The message carries the numbers that decided it (scores, thresholds, times).
    """
