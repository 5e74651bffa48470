"""Recorded speech -> timed utterance: the entry point "align a recording".

It yields the same :class:`~ruth_engine.timed.TimedUtterance` as synthesis, so the
schedule is derived the same way (docs/alignment.md).
"""

from ruth_engine.align.aligner import align, align_markup
from ruth_engine.align.errors import AlignmentError

__all__ = ["align", "align_markup", "AlignmentError"]
