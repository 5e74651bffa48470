"""Recorded speech -> timed utterance: the entry point "align a recording".

It yields the same :class:`~ruth_engine.timed.TimedUtterance` as synthesis, so the
schedule is derived the same way (docs/alignment.md). The aligner (numpy, pocketsphinx)
loads on first use, so that importing the package's errors costs nothing.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ruth_engine.align.errors import AlignmentError

if TYPE_CHECKING:
    from ruth_engine.align.aligner import align, align_markup

__all__ = ["align", "align_markup", "AlignmentError"]


def __getattr__(name: str) -> Any:
    if name in ("align", "align_markup"):
        from ruth_engine.align import aligner

        return getattr(aligner, name)
    raise AttributeError(f"module 'ruth_engine.align' has no attribute {name!r}")
