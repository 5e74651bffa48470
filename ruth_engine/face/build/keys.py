"""Key offsets of every deformation, from analytic region masks on the assembled head.

A deformation is a list of (parameter value, offsets (n_vertices, 3)) keys; the engine
interpolates piecewise-linearly between them, from zero offset at 0. Rotations (the jaw,
the lids) get several keys so that in-between values follow the arc, not the chord.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Callable

import numpy as np
from numpy.typing import NDArray

from ruth_engine.face.build import layout as L
from ruth_engine.face.build import parts as P
from ruth_engine.face.build.sdf import F, smoothstep
from ruth_engine.face.model import Part
from ruth_engine.face.params import DEFORMATIONS

if TYPE_CHECKING:
    from ruth_engine.face.build.bake import Assembly

Keys = list[tuple[float, F]]


def _gauss2(x: F, y: F, cx: float, cy: float, sx: float, sy: float) -> F:
    out: F = np.exp(-(((x - cx) / sx) ** 2) - ((y - cy) / sy) ** 2)
    return out


class Masks:
    """Region weights on the assembled head, shared by the deformations."""

    def __init__(self, a: Assembly) -> None:
        self.a = a
        v = a.v
        self.x, self.y, self.z = v[:, 0], v[:, 1], v[:, 2]
        self.ax = np.abs(self.x)
        self.sgn = np.sign(self.x)
        self.skin = a.part == Part.SKIN
        self.face = self.skin & (a.fields[:, 2] < 0)  # skin, not hair
        dy = self.y - L.MOUTH_Y - L.mouth_curve(self.x) * np.exp(-((self.ax / 0.24) ** 4))
        self.dy = dy
        # Upper/lower split: knife-sharp between the lips, broadening across the cheeks.
        wide = 0.008 + 0.3 * smoothstep(0.12, 0.5, self.ax)
        sharp = 0.008 + 0.08 * smoothstep(0.12, 0.3, self.ax)
        self.low_wide = smoothstep(-1.0, 1.0, -dy / wide)
        self.low = smoothstep(-1.0, 1.0, -dy / sharp)
        self.up = 1.0 - self.low
        lip_depth = smoothstep(0.55, 0.75, self.z)
        self.mouth = (np.exp(-((self.ax / 0.25) ** 4)) * np.exp(-((dy / 0.13) ** 2)) * lip_depth) * self.face
        self.lower_lip = self.mouth * np.exp(-(((dy + 0.04) / 0.07) ** 2)) * self.low
        self.upper_lip = self.mouth * np.exp(-(((dy - 0.03) / 0.07) ** 2)) * self.up
        self.corner = np.clip((self.x / L.MOUTH_HALF_WIDTH) ** 2, 0.0, 1.5)
        self.u = np.clip(self.x / L.MOUTH_HALF_WIDTH, -1.5, 1.5)
        brows = a.part == Part.BROW
        # the skin's part fades out within 6 mm below the hairline: the brows move the forehead,
        # not the hair's colour edge
        below_hair = smoothstep(0.0, 0.06, -a.fields[:, 2])
        self.brow_region = (self.face * below_hair * smoothstep(0.35, 0.65, self.z) + brows) * smoothstep(0.06, 0.2, self.y)

    def part(self, part: Part, lid: int | None = None) -> NDArray[np.bool_]:
        sel: NDArray[np.bool_] = self.a.part == part
        if lid is not None:
            sel = sel & (self.a.lid == lid)
        return sel


def _vec(dx: F | float, dy: F | float, dz: F | float, n: int) -> F:
    return np.stack([np.broadcast_to(dx, (n,)), np.broadcast_to(dy, (n,)), np.broadcast_to(dz, (n,))], 1)


def jaw_weight(m: Masks) -> F:
    w = m.low_wide * smoothstep(-0.3, 0.25, m.z) * smoothstep(-1.15, -0.8, m.y) * m.skin
    w = np.where(m.part(Part.TEETH, lid=3), 1.0, w)
    w = np.where(m.part(Part.TONGUE), 1.0, w)  # the tongue rides on the jaw with the lower teeth
    return w


def rotate_x(v: F, pivot: tuple[float, float, float], angle: F) -> F:
    q = v - np.asarray(pivot)
    c, s = np.cos(angle), np.sin(angle)
    out = q.copy()
    out[:, 1] = q[:, 1] * c - q[:, 2] * s
    out[:, 2] = q[:, 1] * s + q[:, 2] * c
    res: F = out + np.asarray(pivot)
    return res


# How much the corners of the lower lip lag the jaw at each key: at a small opening the
# corners stay together and the lips part in the middle (a release opens from the centre).
CORNER_LAG = {0.25: 0.75, 0.5: 0.4, 0.75: 0.12, 1.0: 0.0}


def corner_weight(m: Masks) -> F:
    """1 on the lower lip towards its corners, fading into the cheek and the chin."""
    au = np.abs(m.u)
    w: F = (smoothstep(0.3, 0.95, au) * np.exp(-((np.maximum(au - 1.0, 0.0) / 0.35) ** 2))
            * np.exp(-((m.dy / 0.07) ** 2)) * m.low * m.face)
    return w


def jaw(m: Masks) -> Keys:
    w = jaw_weight(m)
    cw = corner_weight(m)
    return [(t, rotate_x(m.a.v, L.JAW_HINGE, w * (1 - lag * cw) * math.radians(L.JAW_OPEN_DEG * t))
             - m.a.v) for t, lag in CORNER_LAG.items()]


def stretch(m: Masks) -> Keys:
    n = len(m.x)
    thin = -0.25 * m.dy * np.exp(-((m.dy / 0.06) ** 2))
    return [(1.0, _vec(0.075 * m.u * m.mouth, thin * m.mouth, -0.03 * m.corner * m.mouth, n))]


def lower_corners(m: Masks) -> Keys:
    n = len(m.x)
    dy = (-0.032 * m.corner + 0.003 * (1 - np.minimum(m.corner, 1)) * m.low) * m.mouth
    return [(1.0, _vec(0.0, dy, -0.005 * m.corner * m.mouth, n))]


def round_upper(m: Masks) -> Keys:
    n = len(m.x)
    flat = 1 - np.minimum(m.corner, 1)
    dx = (-0.4 * m.up - 0.2 * m.low) * m.x * m.mouth
    # the lips push forward (seen in profile), the upper more than the lower
    dz = (0.08 * m.upper_lip + 0.035 * m.lower_lip) * (1 - 0.5 * np.minimum(m.corner, 1))
    return [(1.0, _vec(dx, 0.022 * m.upper_lip * flat, dz, n))]


def raise_upper(m: Masks) -> Keys:
    n = len(m.x)
    w = m.upper_lip * (1 - 0.5 * np.minimum(m.corner, 1))
    return [(1.0, _vec(0.0, 0.04 * w, 0.008 * w, n))]


def pout_lower(m: Masks) -> Keys:
    n = len(m.x)
    return [(1.0, _vec(0.0, -0.012 * m.lower_lip, 0.08 * m.lower_lip, n))]


def lower_lower(m: Masks) -> Keys:
    n = len(m.x)
    w = m.lower_lip * (1 - 0.6 * np.minimum(m.corner, 1))
    return [(1.0, _vec(0.0, -0.06 * w, 0.012 * w, n))]


def tuck_lower(m: Masks) -> Keys:
    n = len(m.x)
    # back under the upper incisors (their edges are 0.02 below the mouth line and 0.13
    # behind the lips' front), the top of the lip rolled in against them
    w = m.lower_lip * (1 - 0.5 * np.minimum(m.corner, 1))
    roll = smoothstep(-0.06, 0.0, m.dy) * w
    return [(1.0, _vec(0.0, -0.004 * w - 0.008 * roll, -0.095 * w - 0.025 * roll, n))]


# Per key: how far the tip rises, how far it comes forward (to just behind the upper incisors)
# and how much narrower it gets. Seen from the front with the jaw open, the tongue's front
# then stands as a pink wall from the lower teeth up to the upper ones, dark at its sides.
TONGUE_UP_LIFT = {0.5: 0.115, 1.0: 0.17}
TONGUE_UP_FORWARD = {0.5: 0.015, 1.0: 0.03}
TONGUE_UP_NARROW = {0.5: 0.2, 1.0: 0.35}


def tongue_up(m: Masks) -> Keys:
    """The tip curls up to the ridge behind the upper teeth (t, d, l, n; two keys)."""
    e = m.a.extra * m.part(Part.TONGUE)
    n = len(m.x)
    return [(k, _vec(-TONGUE_UP_NARROW[k] * m.x * e, TONGUE_UP_LIFT[k] * e ** 1.5, TONGUE_UP_FORWARD[k] * e, n))
            for k in TONGUE_UP_LIFT]


TONGUE_OUT_JAW_DEG = L.TONGUE_OUT_JAW_DEG  # the jaw drops a little so the tongue passes between the teeth
# Per key: how far the tip rises (it comes to the gap between the incisors' edges, ahead of
# them, so it shows between the teeth in a front view) and how far the tongue comes forward.
# The jaw opens first (fully by the first key), so the tongue never meets closed teeth.
TONGUE_OUT_LIFT = {0.25: 0.085, 0.5: 0.105, 1.0: 0.125}
TONGUE_OUT_FORWARD = {0.25: 0.04, 0.5: 0.145, 1.0: 0.235}


def tongue_out(m: Masks) -> Keys:
    """The tongue slides forward between the teeth, flattening; the jaw parts a little with it
    (three keys, so the jaw follows its arc and the tongue clears the teeth all the way)."""
    t = m.part(Part.TONGUE)
    e = m.a.extra * t
    n = len(m.x)
    w = jaw_weight(m)
    keys = []
    for k in TONGUE_OUT_LIFT:
        opened = rotate_x(m.a.v, L.JAW_HINGE, w * math.radians(TONGUE_OUT_JAW_DEG * min(1.0, 4.0 * k)))
        # narrower and flatter as it comes out, so it passes between the rows of teeth
        slide = _vec(-0.35 * m.x * t * k,
                     TONGUE_OUT_LIFT[k] * e - 0.4 * (m.y - (L.MOUTH_Y - 0.1)) * t * k,
                     TONGUE_OUT_FORWARD[k] * (0.7 * t + 0.3 * e), n)
        keys.append((k, opened - m.a.v + slide))
    return keys


def _brow(m: Masks, cx: float, cy: float, sx: float, sy: float) -> F:
    out: F = _gauss2(m.ax, m.y, cx, cy, sx, sy) * m.brow_region
    return out


def brow_inner(m: Masks) -> Keys:
    g = _brow(m, 0.13, 0.26, 0.15, 0.15)
    return [(1.0, _vec(0.0, 0.1 * g, 0.01 * g, len(g)))]


def brow_outer(m: Masks) -> Keys:
    g = _brow(m, 0.45, 0.24, 0.17, 0.15)
    return [(1.0, _vec(0.0, 0.095 * g, 0.0, len(g)))]


def frown(m: Masks) -> Keys:
    g = _brow(m, 0.12, 0.25, 0.16, 0.13)
    return [(1.0, _vec(-0.05 * m.sgn * g, -0.065 * g, 0.02 * g, len(g)))]


def _lid_keys(m: Masks, upper: bool, closes: list[float], values: list[float]) -> Keys:
    keys = []
    for t, c in zip(values, closes):
        off = np.zeros_like(m.a.v)
        for e, centre in enumerate(L.EYE_CENTRES):
            side = -1 if centre[0] < 0 else 1
            sel = m.part(Part.LID, lid=1 if upper else 2) & (m.a.side == side)
            off[sel] = P.lid_points(centre, side, upper, close=c) - m.a.v[sel]
        keys.append((t, off))
    return keys


def blink(m: Masks) -> Keys:
    vals = [0.2, 0.4, 0.6, 0.8, 1.0]
    up = _lid_keys(m, True, vals, vals)
    low = _lid_keys(m, False, [0.1 * v for v in vals], vals)
    return [(t, a + b) for (t, a), (_, b) in zip(up, low)]


def smile(m: Masks) -> Keys:
    n = len(m.x)
    wide = np.exp(-((m.ax / 0.42) ** 4)) * np.exp(-((m.dy / 0.24) ** 2)) * smoothstep(0.3, 0.7, m.z) * m.face
    cs = smoothstep(0.0, 1.0, m.ax / 0.17)
    # The corners go out, up and back, the upper and the lower lip alike: a smile never parts
    # closed lips (the jaw and the speech deformations open them).
    mouth = _vec(0.035 * m.sgn * cs * wide, 0.07 * cs ** 2 * wide, -0.03 * cs * wide, n)
    cheek = _gauss2(m.ax, m.y, 0.33, -0.28, 0.17, 0.14) * m.face * smoothstep(0.3, 0.6, m.z)
    cheeks = _vec(0.0, 0.025 * cheek, 0.012 * cheek, n)
    (_, lid_half), (_, lid_full) = _lid_keys(m, False, [0.3, 0.6], [0.5, 1.0])
    return [(0.5, 0.6 * mouth + 0.3 * cheeks + lid_half), (1.0, mouth + cheeks + lid_full)]


SLIT_GAP = 0.0105  # a little more than the slit's half-height (0.009): the lips press at rest
SLIT_REACH = 0.025  # how far above and below the mouth line the seal reaches


def seal(m: Masks) -> F:
    """Offsets (n, 3) that close the slit between the lips: the rest mouth is sealed.

    The skin is meshed with a thin slit between the lips (so that the one surface runs into
    the mouth and the jaw can open it); here each lip's side of the slit moves to the mouth
    line and a little past it, so the lips meet and press. The shift fades within a few
    millimetres of the mouth line (the lips' outer surfaces barely move) and along the slit
    to nothing at the corners, where the slit ends. The deformation keys are computed on
    the unsealed geometry, whose masks tell the lips apart, and added to the sealed rest."""
    u2 = np.clip(1.0 - (m.x / (L.MOUTH_HALF_WIDTH + 0.005)) ** 2, 0.0, 1.0)
    gap = SLIT_GAP * np.sqrt(u2)
    near = m.skin * smoothstep(0.5, 0.62, m.z)
    dy = -np.sign(m.dy) * gap * np.exp(-((m.dy / SLIT_REACH) ** 2)) * near
    return _vec(0.0, dy, 0.0, len(m.x))


MAKERS: dict[str, Callable[[Masks], Keys]] = {
    "jaw": jaw, "stretch": stretch, "lower_corners": lower_corners, "round_upper": round_upper,
    "raise_upper": raise_upper, "pout_lower": pout_lower, "lower_lower": lower_lower,
    "tuck_lower": tuck_lower, "tongue_up": tongue_up, "tongue_out": tongue_out,
    "brow_inner": brow_inner, "brow_outer": brow_outer, "frown": frown, "smile": smile, "blink": blink,
}


def all_keys(a: Assembly) -> tuple[tuple[str, ...], list[int], list[float], F]:
    """Every key of every deformation: (names, deformation index, value, offsets)."""
    return all_keys_of(Masks(a))


def all_keys_of(m: Masks) -> tuple[tuple[str, ...], list[int], list[float], F]:
    kdef: list[int] = []
    kval: list[float] = []
    offs: list[F] = []
    for i, name in enumerate(DEFORMATIONS):
        for t, off in MAKERS[name](m):
            kdef.append(i)
            kval.append(t)
            offs.append(off)
    stacked: F = np.stack(offs)
    return DEFORMATIONS, kdef, kval, stacked
