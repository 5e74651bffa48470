"""Debian's Asterisk prompt packages as benchmark recordings: each prompt's name, recording and
text, read from ``asterisk-core-sounds-LANG``'s listing (``core-sounds-LANG.txt.gz``, lines
``name: text``) and the ``-wav`` package's folder (``ROOT/usr/share/...``: ``/`` where installed,
or a folder ``dpkg-deb -x`` unpacked them into). Which prompts a benchmark takes is its own
rule (align_fit.py, align_languages.py)."""

from __future__ import annotations

import gzip
from pathlib import Path


def listed_prompts(roots: list[Path], code: str, voice: str) -> list[tuple[str, Path, str]]:
    """(name, recording, text) of every listed prompt that has a recording under one of
    ``roots``, in the listing's order (the first root with the listing gives it); [] where
    none has it. ``voice``: the sounds' folder ("en_US_f_Allison")."""
    listings = [r / "usr/share/doc" / f"asterisk-core-sounds-{code}" / f"core-sounds-{code}.txt.gz"
                for r in roots]
    sounds = [r / "usr/share/asterisk/sounds" / voice for r in roots]
    listing = next((f for f in listings if f.is_file()), None)
    if listing is None:
        return []
    out = []
    for line in gzip.open(listing, "rt", encoding="utf-8-sig").read().splitlines():
        name, colon, text = line.partition(":")
        wav = next((s / (name.strip() + ".wav") for s in sounds
                    if (s / (name.strip() + ".wav")).is_file()), None)
        if not line.startswith(";") and colon and wav is not None:
            out.append((name.strip(), wav, text))
    return out
