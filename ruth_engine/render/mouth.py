"""Measuring the mouth in rendered close-ups (the ``mouth`` view): how much of the dark inside
of the mouth shows, where, and how two mouths differ (numpy only). Used by the closure and
viseme image tests and by tools/viseme_sheet.py."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ruth_engine.render.camera import projection, view_matrix

Image = NDArray[np.uint8]

# Luminance (0..1) under which a pixel counts as the dark inside of the mouth: the lit mouth
# lining is 0.05-0.2; lips, teeth, tongue and skin are all above 0.3 in the mouth view.
DARK = 0.25
# The box round the lips in model units (x half-width, y below and above the mouth line).
BOX = (0.3, -0.2, 0.1)
MOUTH_LINE = (0.0, -0.5, 0.82)


def pixel(point: tuple[float, float, float], size: tuple[int, int], view: str = "mouth"
          ) -> tuple[int, int]:
    """Where a model point lands in an image of ``size`` (w, h): (row, column)."""
    p = projection(size[0] / size[1], view) @ view_matrix(view) @ np.array([*point, 1.0])
    x, y = p[0] / p[3], p[1] / p[3]
    return int((1 - y) / 2 * size[1]), int((x + 1) / 2 * size[0])


def mouth_box(size: tuple[int, int], view: str = "mouth") -> tuple[slice, slice]:
    """Rows and columns of the mouth region in an image of ``size`` seen from ``view``
    (a front view: ``front`` or ``mouth``)."""
    x, lo, hi = BOX
    c = MOUTH_LINE
    top, left = pixel((c[0] - x, c[1] + hi, c[2]), size, view)
    bottom, right = pixel((c[0] + x, c[1] + lo, c[2]), size, view)
    return slice(max(top, 0), bottom), slice(max(left, 0), right)


def dark_mask(img: Image, view: str = "mouth") -> NDArray[np.bool_]:
    """Dark mouth-inside pixels of the mouth region (rows, cols of the box)."""
    rows, cols = mouth_box((img.shape[1], img.shape[0]), view)
    lum = img[rows, cols].astype(np.float64) @ np.array([0.299, 0.587, 0.114]) / 255.0
    out: NDArray[np.bool_] = lum < DARK
    return out


def dark_area(img: Image, view: str = "mouth") -> int:
    """How many pixels of the mouth region show the dark inside of the mouth."""
    return int(dark_mask(img, view).sum())


def region(img: Image, view: str = "mouth") -> NDArray[np.float64]:
    """The mouth region of an image, as floats 0..1."""
    rows, cols = mouth_box((img.shape[1], img.shape[0]), view)
    out: NDArray[np.float64] = img[rows, cols].astype(np.float64) / 255.0
    return out


def difference(a: Image, b: Image, view: str = "mouth") -> float:
    """Mean absolute difference (0..1) of two mouth regions, over pixels and channels."""
    return float(np.abs(region(a, view) - region(b, view)).mean())
