"""Per-vertex colour fields on the skin and the importance that steers decimation."""

from __future__ import annotations

import numpy as np

from ruth_engine.face.build import layout as L
from ruth_engine.face.build import skin as S
from ruth_engine.face.build.sdf import F, smoothstep


def _gauss(v: F, c: tuple[float, float, float], s: float) -> F:
    d2 = np.sum((v - np.asarray(c)) ** 2, axis=1)
    out: F = np.exp(-d2 / (s * s))
    return out


def skin_fields(v: F) -> F:
    """Columns lip, inner, hair, cloth, blush (the model's FIELD_NAMES order), (n, 5)."""
    lip = 0.008 - S.lips(v)  # a little past the lips' solid: the smoother muzzle covers their edges
    inner = np.minimum(-S.solid(v) - 0.035, 0.03 - S.mouth_opening(v))
    # no hair on the ears, however low the hairline runs behind them
    hair = np.where(S.mouth_opening(v) > 0.05, np.minimum(v[:, 1] - S.hair_height(v), S.ears(v) - 0.02), -1.0)
    cloth = S.collar_height(v) - v[:, 1]
    m = v.copy()
    m[:, 0] = np.abs(m[:, 0])
    blush = _gauss(m, (0.37, -0.3, 0.6), 0.16)
    return np.stack([lip, inner, hair, cloth, blush], axis=1)


def shade_field(v: F) -> F:
    """The spare field: 0 to 1, how much the shader darkens a point for a hollow that the coarse
    mesh cannot shade by itself: the ears' bowls, the nostrils, the creases behind the nose's
    wings, and the grooves between the hair's clumps (nothing at the hairline, where the grooves
    start), (n,)."""
    groove = (1.0 - S.clump_ridge(v)) * smoothstep(0.0, 0.1, v[:, 1] - S.hair_height(v))
    nostrils = np.minimum(1.4 * S.nostrils(v), 1.0)  # dark over most of the underside beside the columella
    # a soft shadow on the forehead under the fringe's edge, which stands off the skin
    below = S.hair_height(v) - v[:, 1]
    fringe = 0.8 * S.fringe_front(v) * smoothstep(0.05, 0.0, below) * (below > 0.0)
    crease = 0.85 * S.ala_crease(v)
    out: F = np.maximum.reduce([S.ear_cavity(v), groove, nostrils, fringe, crease])
    return out


WING_WEIGHT = 4.0  # within the nose's own budget (bake.REGIONS), more of it on the wings
TORSO_WEIGHT = 0.15  # under the shirt, below the shoulders' top: plain cloth, few triangles
# the neck, where the head's turn fades (head_weight): 5 since round 8 (4 before), whose
# face took a few of the rest's faces, and a long edge on the throat crossed the fade
NECK_WEIGHT = 5.0


def importance(v: F) -> F:
    m = v.copy()
    m[:, 0] = np.abs(m[:, 0])
    w = 1.0 + 4.0 * _gauss(m, (0.0, L.MOUTH_Y, L.MOUTH_Z), 0.2)
    w += 4.0 * _gauss(m, (0.0, L.MOUTH_Y, L.MOUTH_Z), 0.08)
    w += 4.0 * _gauss(m, (L.MOUTH_HALF_WIDTH, L.MOUTH_Y + L.MOUTH_UPTURN, L.MOUTH_Z - 0.05), 0.05)  # the corners
    for c in L.EYE_CENTRES[1:]:
        w += 3.0 * _gauss(m, c, 0.26)
    # the eye openings' rims: coarse triangles there let the lid shells (just under the
    # skin) show through as grey or pink wedges at the corners
    near_eyes = np.sum((m - np.asarray(L.EYE_CENTRES[1])) ** 2, axis=1) < 0.3 ** 2
    rim = np.zeros(len(v))
    rim[near_eyes] = np.exp(-((S.eye_dimples(v[near_eyes]) / 0.03) ** 2))
    w += 4.0 * rim
    # the lips' colour edge (a threshold of the lip field): steps show where it crosses coarse
    # triangles, most at the corners
    near_mouth = _gauss(m, (0.0, L.MOUTH_Y, L.MOUTH_Z), 0.25) > 0.01
    lip_edge = np.zeros(len(v))
    lip_edge[near_mouth] = np.exp(-((S.lips(v[near_mouth]) / 0.015) ** 2))
    w += 3.0 * lip_edge
    w += 2.0 * _gauss(m, (0.0, -0.2, 0.9), 0.18)  # nose
    w += WING_WEIGHT * _gauss(m, S.ALA_CENTRE, 0.055)  # the wings and their crease into the cheek
    w += 2.0 * _gauss(m, (0.0, -0.22, 0.99), 0.07)  # the lobule's dome, round in profile
    # the bridge between the eyes: long triangles on its sides shaded as dark lines
    w += 3.0 * _gauss(m, (0.0, 0.0, 0.82), 0.1)
    w += 2.0 * _gauss(m, (0.0, -0.3, 0.6), 0.6)  # the whole face
    # the hairline, the nape's too; not on the ears, round which it runs 3 mm clear (round 8):
    # there it took the ear's own budget from the ridge and the bowl for the rim
    off_ears = smoothstep(0.0, 0.015, S.ear_envelope(v))
    w += 3.0 * np.exp(-(((v[:, 1] - S.hair_height(v)) / 0.06) ** 2)) * (v[:, 1] > -0.95) * off_ears
    w += 5.0 * _gauss(m, (0.8, -0.05, -0.1), 0.2)  # the ears' rims and bowls (within their own budget)
    # (no extra weight on the hair's clumps: the free-standing locks over them give the hair its form)
    w += NECK_WEIGHT * np.exp(-(((v[:, 1] + 1.08) / 0.3) ** 2))  # the neck, where the head's turn fades
    # the neckline, where the shirt's edge stands off the skin: coarse triangles across it
    # made a ragged colour edge and a polygonal rim
    w += 4.0 * np.exp(-(((v[:, 1] - S.collar_height(v)) / 0.025) ** 2))
    w *= np.where(v[:, 1] < -1.5, TORSO_WEIGHT, 1.0)
    return w
