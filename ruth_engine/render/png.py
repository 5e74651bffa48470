"""A minimal PNG writer (zlib only), so stills need no imaging library."""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

import numpy as np
from numpy.typing import NDArray


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def encode_png(rgb: NDArray[np.uint8]) -> bytes:
    """PNG bytes of an (h, w, 3) uint8 image, top row first."""
    h, w, _ = rgb.shape
    raw = np.concatenate([np.zeros((h, 1), np.uint8), rgb.reshape(h, w * 3)], axis=1)
    head = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", head) + _chunk(b"IDAT", zlib.compress(raw.tobytes(), 6)) + _chunk(b"IEND", b"")


def write_png(rgb: NDArray[np.uint8], path: Path) -> None:
    """Write atomically: a failed write leaves no half-written file behind."""
    from ruth_engine.fileio import atomic_write_bytes

    atomic_write_bytes(path, encode_png(rgb))  # errors name ``path``, not a temporary file
