"""The skin as one signed distance field: head, face, hair volume, neck and shoulders.

Smooth unions of ellipsoids and capsules; the mouth is a flat slit between the lips
joined to a cavity behind them, so the one closed skin surface runs in through the lips
and lines the mouth. Hair is extra volume on the cranium, told apart by colour.
"""

from __future__ import annotations

import numpy as np

from ruth_engine.face.build import layout as L
from ruth_engine.face.build.sdf import F, capsule, ellipsoid, gradient, smax, smin, smoothstep


def _mirror(p: F) -> F:
    q = p.copy()
    q[:, 0] = np.abs(q[:, 0])
    return q


CRANIUM_CENTRE = (0.0, 0.22, -0.01)
CRANIUM_FRONT, CRANIUM_BACK = 0.82, 0.71  # the cranium's depth in front of and behind its centre
FOREHEAD_SLOPE = 0.16  # how much shallower the cranium is in front at the top than at the brow


def cranium(p: F) -> F:
    # shorter behind than in front of the ears, so the back of the head does not outweigh the
    # face in profile; in front the forehead slopes back a little from the brow ridge
    # (CRANIUM_FRONT), so the face is not a vertical wall from the hairline to the chin
    front = p[:, 2] > CRANIUM_CENTRE[2]
    rz = np.where(front, CRANIUM_FRONT / (1.0 + FOREHEAD_SLOPE * smoothstep(0.15, 0.8, p[:, 1])), CRANIUM_BACK)
    return ellipsoid(p, CRANIUM_CENTRE, np.stack([np.full(len(p), 0.76), np.full(len(p), 0.88), rz], axis=1))


def face_mass(p: F) -> F:
    m = _mirror(p)
    d = cranium(p)
    d = smin(d, ellipsoid(p, (0.0, -0.14, 0.16), (0.66, 0.56, 0.6)), 0.2)
    # A short, round lower face: the jaw stays inside the cheeks' line and ends in a soft chin.
    d = smin(d, ellipsoid(p, (0.0, -0.44, 0.3), (0.49, 0.3, 0.44)), 0.2)  # jaw
    d = smin(d, ellipsoid(m, (0.33, -0.24, 0.5), (0.29, 0.25, 0.27)), 0.16)  # full cheeks
    # cheekbones: a soft shelf below and outside the eyes, so the face turns a corner in
    # three-quarter view instead of rounding off like a ball
    d = smin(d, ellipsoid(m, (0.46, -0.13, 0.46), (0.2, 0.1, 0.2)), 0.1)
    # the jaw line, from below the ear to the chin: an edge in profile and three-quarter view
    d = smin(d, capsule(m, (0.43, -0.47, 0.0), (0.24, -0.63, 0.4), 0.055), 0.16)
    d = smin(d, ellipsoid(p, (0.0, -0.72, 0.71), (0.22, 0.13, 0.18)), 0.22)  # chin
    d = smin(d, ellipsoid(p, (0.0, -0.44, 0.54), (0.3, 0.19, 0.24)), 0.22)  # muzzle
    d = smin(d, capsule(m, (0.1, 0.22, 0.715), (0.45, 0.245, 0.585), 0.1), 0.14)  # brow ridge
    # the brow ridge's middle (glabella), from which the nose's bridge springs in profile
    d = smin(d, ellipsoid(p, (0.0, 0.16, 0.74), (0.16, 0.09, 0.07)), 0.1)
    return d + CHEEK_SETBACK * cheek_setback(p)


CHEEK_SETBACK = 0.045  # how far the front of the cheeks is set back, at most (round 8)


def cheek_setback(p: F) -> F:
    """0 to 1: how much of CHEEK_SETBACK the face's front is set back at each point. The
    smooth unions of the face, the cheeks and the muzzle left the front within 1 mm of one
    plane from the nose's side to below the pupils, so the face read broad and flat from the
    front; set back more the further out from the nose (none at its side, all from 4 cm out),
    it turns away towards the cheekbones. Not near the eyes (the lids' shells lie just under
    the skin there), the mouth's corners or round the side of the face (the cheekbone in
    profile stays where it was)."""
    ax = np.abs(p[:, 0])
    eye = np.linalg.norm(np.column_stack([ax, p[:, 1], p[:, 2]]) - np.asarray(L.EYE_CENTRES[1]), axis=1)
    out: F = (smoothstep(0.1, 0.4, ax) * smoothstep(0.62, 0.45, ax)
              * smoothstep(-0.6, -0.32, p[:, 1]) * smoothstep(0.2, -0.05, p[:, 1])
              * smoothstep(0.55, 0.75, p[:, 2]) * smoothstep(0.2, 0.42, eye))
    return out


def nose(p: F) -> F:
    # a bridge that springs from the brow and stands clear of the face in profile, narrower
    # between the eyes than at the tip: steeper below the brow, then sloping out to the tip,
    # so the dorsum is a gentle scoop rather than a beak's straight line
    d = cone(p, (0.0, 0.1, 0.775), (0.0, -0.08, 0.86), 0.03, 0.036)
    d = smin(d, cone(p, (0.0, -0.08, 0.86), (0.0, -0.18, 0.948), 0.036, 0.045), 0.02)
    # the lobule: a round tip, taller and fuller than the bridge (not a beak's point)
    d = smin(d, ellipsoid(p, (0.0, -0.215, 0.963), (0.068, 0.064, 0.068)), 0.05)
    # the columella, from the tip's underside back to the lip: a defined tip in profile
    d = smin(d, capsule(p, (0.0, -0.255, 0.955), (0.0, -0.29, 0.875), 0.022), 0.03)
    return d


ALA_CENTRE = (0.08, -0.262, 0.885)  # the middle of a wing (mirrored)


def alae(p: F) -> F:
    """The nose's wings: a rounded lobe each side of the tip's base, swept back to the cheek,
    joined to the tip by the alar rim; blended into the face over a short radius (``bald``),
    so a crease runs round each wing where it meets the cheek, in profile and three-quarter."""
    m = _mirror(p)
    d = ellipsoid(m, ALA_CENTRE, (0.056, 0.042, 0.074))
    return smin(d, capsule(m, (0.03, -0.263, 0.945), (0.08, -0.27, 0.87), 0.024), 0.03)


def ala_crease(p: F) -> F:
    """0 away from the crease, up to 1 in it: where a wing meets the cheek behind and below it
    (the alar-facial groove), both the wing's and the face's surfaces pass through the point
    (each about a quarter of the blend radius off it). The shade field darkens it, so the
    crease reads in profile and three-quarter view although the normals there are low-passed."""
    lift = 0.25 * ALA_BLEND
    a, f = alae(p) - lift, face_mass(p) - lift
    near = np.exp(-((a / 0.012) ** 2) - (f / 0.012) ** 2)
    # strongest behind and below the wing, fainter over its top (the alar groove), where it
    # blends into the nose's side
    m = _mirror(p)
    out: F = near * (0.5 + 0.5 * smoothstep(-0.22, -0.25, p[:, 1])) * smoothstep(0.95, 0.9, m[:, 2])
    return out


NOSTRIL = (0.042, -0.292, 0.93)  # the middle of a nostril, on the nose's underside (mirrored)
NOSTRIL_RADII = (0.022, 0.014, 0.03)


def nostrils(p: F) -> F:
    """0 away from the nostrils, up to 1 in them: how dark the shader makes the nose's
    underside either side of the columella, so the nostrils read without openings in the
    mesh (a carved opening decimated into a bright rim that the key light caught)."""
    q = (_mirror(p) - np.asarray(NOSTRIL)) / np.asarray(NOSTRIL_RADII)
    out: F = smoothstep(1.8, 0.4, np.linalg.norm(q, axis=1))  # nothing beyond 1.8 radii
    return out


EAR_ROOT = (0.755, -0.035, -0.075)  # the ear's frame origin (mirrored): in the head, at the concha
EAR_FLARE = 0.55  # radians: the ear's plane turned forward about the vertical, so its back rim stands off
EAR_TILT = 0.26  # radians: its long axis leans back at the top (in profile)
EAR_FACE = 0.0  # the ear's front face (the scapha's floor), along the ear's outward axis
HELIX_RADIUS = 0.027  # the rolled rim's radius
ANTIHELIX_RADIUS = 0.02


def _ear_frame(p: F) -> F:
    """Points in the ear's frame (mirrored), columns (out, up, forward): the ear's plane is
    turned forward (EAR_FLARE: it shows from the front and its back rim stands off the head)
    and its long axis leans back (EAR_TILT), as a real ear's does in profile."""
    q = _mirror(p) - np.asarray(EAR_ROOT)
    c, s = np.cos(EAR_FLARE), np.sin(EAR_FLARE)
    a, b, f = q[:, 0] * c + q[:, 2] * s, q[:, 1], -q[:, 0] * s + q[:, 2] * c
    ct, st = np.cos(EAR_TILT), np.sin(EAR_TILT)
    return np.stack([a, b * ct - f * st, b * st + f * ct], axis=1)


def ear_point(q: F) -> F:
    """Model points (on the model's left, x > 0) of points (n, 3) given in the ear's frame
    (out, up, forward): the inverse of ``_ear_frame``."""
    ct, st = np.cos(EAR_TILT), np.sin(EAR_TILT)
    a, b, f = q[:, 0], q[:, 1] * ct + q[:, 2] * st, -q[:, 1] * st + q[:, 2] * ct
    c, s = np.cos(EAR_FLARE), np.sin(EAR_FLARE)
    out: F = np.stack([a * c - f * s, b, a * s + f * c], axis=1) + np.asarray(EAR_ROOT)
    return out


def _ellipse(u: F, v: F, centre: tuple[float, float], radii: tuple[float, float]) -> F:
    """Approximate signed distance to an ellipse in the ear's plane."""
    x, y = (u - centre[0]) / radii[0], (v - centre[1]) / radii[1]
    k0 = np.hypot(x, y)
    k1 = np.hypot(x / radii[0], y / radii[1])
    out: F = k0 * (k0 - 1.0) / np.maximum(k1, 1e-9)
    return out


EAR_SHELL = ((-0.02, 0.045), (0.135, 0.2))  # the outline's upper part in (forward, up): centre, radii
EAR_LOBE = ((-0.005, -0.165), (0.072, 0.085))


def _ear_outline(q: F) -> F:
    """Signed distance to the ear's outline, in its plane (the upper shell and the lobe)."""
    f, b = q[:, 2], q[:, 1]
    return smin(_ellipse(f, b, *EAR_SHELL), _ellipse(f, b, *EAR_LOBE), 0.06)


def _ear_angle(q: F) -> F:
    """Degrees round the shell's centre in the ear's plane: 0 at the top, + forward."""
    out: F = np.degrees(np.arctan2(q[:, 2] - EAR_SHELL[0][0], q[:, 1] - EAR_SHELL[0][1]))
    return out


def _ear_outer(q: F) -> F:
    """The ear's envelope: its outline, from inside the head out to the rim's top."""
    slab = np.abs(q[:, 0] - (EAR_FACE - 0.03)) - (0.03 + HELIX_RADIUS)
    return smax(_ear_outline(q), slab, 0.01)


def ears(p: F) -> F:
    """Stylised ears with form: a rolled rim (helix) from the front over the top and down the
    back into a fleshy lobe; inside it a ridge (antihelix) with its upper fork, the shallow
    groove between the two (scapha), a deep bowl (concha) in front of the ridge, a small flap
    (tragus) over the bowl's front and a bump (antitragus) above the lobe."""
    q = _ear_frame(p)
    a, f, b = q[:, 0], q[:, 2], q[:, 1]
    e = _ear_outline(q)
    ang = _ear_angle(q)
    # the plate: the outline cut out of a slab whose front face is the scapha's floor; its back
    # reaches into the head (the union with the head gives the groove behind the ear)
    plate = smax(e, np.abs(a - (EAR_FACE - 0.053)) - 0.045, 0.012)
    # the helix: a tube just inside the outline, lying on the front face; it fades out low at
    # the back (into the lobe) and at the front, where it runs into the head above the tragus
    on = smoothstep(-165.0, -125.0, ang) * smoothstep(125.0, 90.0, ang)
    r = HELIX_RADIUS * (0.35 + 0.65 * on)
    helix = np.hypot(e + r, a - EAR_FACE) - r
    d = smin(plate, helix, 0.01)
    # the antihelix: a ridge parallel to the rim, a scapha's width inside it, from above the lobe
    # up the back and forward over the top, where it forks (the inferior crus runs forward)
    e_in = _ellipse(f, b, (EAR_SHELL[0][0] + 0.012, EAR_SHELL[0][1] - 0.01), (0.064, 0.108))
    ah_on = smoothstep(-170.0, -140.0, ang) * smoothstep(40.0, 10.0, ang)
    ra = ANTIHELIX_RADIUS * (0.3 + 0.7 * ah_on)
    antihelix = np.hypot(e_in, a - (EAR_FACE - 0.004)) - ra
    crus = capsule(q, (EAR_FACE - 0.006, 0.115, -0.035), (EAR_FACE - 0.012, 0.075, 0.07), 0.012)
    d = smin(d, smin(antihelix, crus, 0.015), 0.012)
    # the concha: a deep bowl in front of the antihelix, down to the ear's opening, split at the
    # top by the helix's root (crus) running in from the front
    concha = ellipsoid(q, (EAR_FACE + 0.012, -0.05, 0.032), (0.062, 0.088, 0.066))
    d = smax(d, -concha, 0.014)
    d = smin(d, capsule(q, (EAR_FACE - 0.005, 0.065, 0.1), (EAR_FACE - 0.02, 0.03, 0.03), 0.012), 0.015)  # crus of the helix
    # the tragus over the bowl's front, the antitragus above the lobe, and the lobe itself
    d = smin(d, ellipsoid(q, (EAR_FACE - 0.006, -0.075, 0.098), (0.032, 0.04, 0.03)), 0.012)
    d = smin(d, ellipsoid(q, (EAR_FACE - 0.008, -0.115, -0.035), (0.02, 0.026, 0.03)), 0.012)
    lobe = ellipsoid(q, (EAR_FACE - 0.022, -0.18, -0.005), (0.028, 0.07, 0.06))
    return smin(d, lobe, 0.025)


def ear_envelope(p: F) -> F:
    """Distance-like to the ear's envelope (mirrored): negative in it, positive outside."""
    return _ear_outer(_ear_frame(p))


EAR_SHADE_STEPS = (0.012, 0.025, 0.045, 0.07)  # how far out along the normal the ear's shade looks


def ear_cavity(p: F) -> F:
    """0 outside the ears, up to 1 in their hollows: how much of the space just off the surface
    along its normal the skin fills (an ambient occlusion of the field, at EAR_SHADE_STEPS), so
    the concha, the groove inside the rim and the creases round the tragus and behind the ear
    darken while the rims and ridges stay light (the soft lighting alone left the ear flat in
    profile), with the depth inside the ear's envelope for the deep bowl; (n,)."""
    env = ear_envelope(p)
    out: F = np.zeros(len(p))
    near = env < 0.03
    if not near.any():
        return out
    q = p[near]
    g = gradient(bald, q)
    n = g / np.maximum(np.linalg.norm(g, axis=1, keepdims=True), 1e-12)
    occ = np.zeros(len(q))
    for h in EAR_SHADE_STEPS:
        occ += np.clip((h - bald(q + h * n)) / h, 0.0, 1.0) / len(EAR_SHADE_STEPS)
    deep = smoothstep(0.012, 0.05, -env[near])
    out[near] = np.maximum(smoothstep(0.03, 0.3, occ), deep) * smoothstep(0.03, 0.0, env[near])
    return out


def lips(p: F) -> F:
    m = _curved(_mirror(p))
    q = _curved(p)
    y, z = L.MOUTH_Y, L.MOUTH_Z
    up = ellipsoid(m, (0.085, y + 0.037, z + 0.045), (0.105, 0.042, 0.062))  # two lobes: cupid's bow
    up = smin(up, ellipsoid(q, (0.0, y + 0.025, z + 0.036), (0.2, 0.031, 0.054)), 0.03)
    low = ellipsoid(q, (0.0, y - 0.043, z + 0.042), (0.18, 0.05, 0.068))
    # the corners: where the lips' ends thin out, a short roll joins them, so no wedge of skin
    # shows between the upper lip's end and the lower's (the slit still cuts through it)
    corner = capsule(m, (0.12, y - 0.006, z + 0.03), (0.185, y - 0.003, z - 0.005), 0.02)
    return smin(smin(up, low, 0.015), corner, 0.02)


def _curved(p: F) -> F:
    """Points in the mouth's frame: the line between the lips bends up at the corners."""
    q = p.copy()
    q[:, 1] -= L.mouth_curve(p[:, 0])
    return q


def neck_and_shoulders(p: F) -> F:
    m = _mirror(p)
    # A neck that leans forward from the shoulders (the column's top further forward than its
    # foot) and sits under the back of the skull, with the nape set in below it
    d = capsule(p, *NECK_AXIS, NECK_RADIUS)
    # the throat, from well under the jaw down to the breastbone: it meets the jaw's underside
    # at an angle (``bald``), not in a long curve
    d = smin(d, ellipsoid(p, (0.0, -1.1, -0.03), (0.25, 0.32, 0.27)), 0.15)
    # the trapezius: a slope from the nape out to the shoulders, seen from the front
    d = smin(d, capsule(m, (0.12, -0.98, -0.36), (0.85, -1.52, -0.32), 0.17), 0.3)
    # the neck's long muscles (sternocleidomastoid), from behind the ears to the top of the
    # breastbone: a V seen from the front, a band down the side of the neck in profile
    d = smin(d, capsule(m, (0.5, -0.45, -0.2), (0.065, -1.36, 0.17), 0.065), 0.1)
    d = smin(d, capsule(m, (0.25, -1.68, -0.24), (1.3, -1.9, -0.3), 0.38), 0.4)  # shoulders
    d = smin(d, ellipsoid(p, (0.0, -2.05, -0.12), (0.98, 0.5, 0.57)), 0.3)  # chest
    d = smin(d, capsule(m, (1.22, -1.95, -0.26), (1.36, -2.9, -0.24), 0.36), 0.25)  # upper arms
    return d


NECK_AXIS = ((0.0, -0.5, -0.15), (0.0, -1.6, -0.3))  # the neck's column: top, foot
NECK_RADIUS = 0.33
NECK_BLEND = (0.15, 0.07)  # the neck's blend into the head behind and under the chin
COLLAR_Y = -1.17  # the shirt's neckline at the sides and the back
COLLAR_DROP = 0.14  # and how much lower it runs at the front
SHIRT_THICKNESS = 0.018  # how far the shirt stands off the skin below the neckline
COLLAR_ROLL = 0.01  # the neckband's roll just below the neckline, over that
COLLAR_RAMP = 0.015  # how far below the neckline the shirt reaches its thickness


def collar_height(p: F) -> F:
    """Height of the shirt's neckline: a crew neck, round and low at the front (flat at the
    bottom, steep at the sides), level at the sides and the back."""
    front = smoothstep(-0.3, 0.2, p[:, 2])
    out: F = COLLAR_Y - COLLAR_DROP * np.exp(-((p[:, 0] / 0.4) ** 4)) * front
    return out


def shirt(p: F) -> F:
    """How far the skin's surface stands out below the neckline: the shirt's cloth and, just
    below the edge, a rolled neckband, so the collar reads as an edge in profile and
    three-quarter view, not only as a change of colour."""
    below = collar_height(p) - p[:, 1]
    roll = COLLAR_ROLL * np.exp(-(((below - 0.02) / 0.014) ** 2))
    out: F = smoothstep(0.0, COLLAR_RAMP, below) * (SHIRT_THICKNESS + roll)
    return out


ALA_BLEND = 0.02  # the wings' blend into the face and the tip: short, so a crease shows


def bald(p: F) -> F:
    """The skin with no hair and no openings."""
    d = smin(face_mass(p), nose(p), 0.07)
    # the wings' crease is sharpest behind and below them (the alar-facial groove); above,
    # they blend into the nose's side
    d = smin(d, alae(p), ALA_BLEND + 0.015 * smoothstep(-0.26, -0.2, p[:, 1]))
    d = smin(d, ears(p), 0.05)
    d = smin(d, lips(p), 0.05)
    # the mentolabial fold: a soft groove between the lower lip and the chin, seen in profile
    d = smax(d, -ellipsoid(p, (0.0, L.MOUTH_Y - 0.118, 0.872), (0.12, 0.022, 0.04)), 0.03)
    # the throat meets the jaw's underside at an angle under the chin; behind, the nape and the
    # sides blend in softly
    k = NECK_BLEND[0] + (NECK_BLEND[1] - NECK_BLEND[0]) * smoothstep(0.0, 0.25, p[:, 2])
    return smin(d, neck_and_shoulders(p) - shirt(p), k)


def hair_height(p: F) -> F:
    """Height of the hairline around the head: a side-swept fringe, high at the temples,
    over the ears, low at the nape."""
    ang = np.arctan2(p[:, 0], p[:, 2])  # 0 at the front, +-pi at the back
    front = np.clip(np.cos(ang), 0, 1)
    back = np.clip(-np.cos(ang), 0, 1)
    side = np.exp(-(((np.abs(ang) - 1.62) / 0.32) ** 2))  # clear of the ears
    h = 0.14 + 0.48 * front ** 1.3 - 0.6 * back ** 1.2 + 0.1 * side
    # behind the ears the hairline drops steeply, then runs low and broad across the nape
    # (the colour keeps off the ears themselves: fields.skin_fields), so from behind and in
    # profile the hair comes down to the neck instead of stopping at the ears like a cap
    a = np.abs(ang)
    behind = np.interp(a, (1.62, 1.95, 2.3, 2.7, np.pi), (0.0, -0.34, -0.3, -0.28, -0.3))
    h = h + behind
    # round each ear the hair comes down two-fifths of the way down the ear (flat-bottomed, not a
    # Gaussian, whose narrow bottom ended the sideburn in a point), and the ear's clearance
    # (below) cuts it in an arc round the ear: in front of the ear a sideburn whose front edge
    # runs down steeply and whose end is blunt, over the ear an arc that follows it, behind it
    # the hair down to the nape
    h = h - SIDEBURN_DROP * smoothstep(*SIDEBURN_FRONT, a) * smoothstep(*SIDEBURN_BACK, a)
    x = p[:, 0]
    # a fringe swept from a parting on the model's left: low over the right brow, with soft
    # broad scallops (low frequency, so the colour edge survives decimation)
    sweep = -0.15 + 0.2 * smoothstep(-0.5, 0.4, x) - 0.05 * np.exp(-(((x + 0.12) / 0.2) ** 2))
    # the locks' tips: the hairline dips where a clump's crest meets it (low frequency, the
    # same clumps the hair is cut into), so the fringe and the nape end in locks, not a
    # helmet's rim
    tips = (clump_ridge(p) - 0.6) * (0.055 * smoothstep(0.2, 0.9, front) + 0.045 * smoothstep(0.3, 0.9, back))
    # round each ear the hair is cut in an arc a little clear of it (ear_clearance), so the
    # hairline follows the ear over its top and down behind it instead of crossing it
    out: F = np.maximum(h + sweep * front - tips, p[:, 1] - (ear_clearance(p) - EAR_HAIR_GAP))
    return out


EAR_HAIR_GAP = 0.03  # how far the hair's edge keeps from an ear's outline


def ear_clearance(p: F) -> F:
    """Roughly how far a point lies from the ear's outline (mirrored), as seen from the side:
    the point is carried across (along x) onto the ear's front face and measured there in the
    ear's plane (negative inside the outline); growing fast more than 0.2 off the plane, so
    that only the side of the head round the ear is near it. (Measured in the ear's plane
    itself, the head behind the flared back rim counted as under the ear, and a band of bare
    skin showed behind the ear in profile.)"""
    q = _ear_frame(p)
    m = _mirror(p)
    m[:, 0] += (EAR_FACE - q[:, 0]) / np.cos(EAR_FLARE)
    e = _ear_outline(_ear_frame(m))
    off = np.maximum(np.abs(q[:, 0] - EAR_FACE) - 0.2, 0.0)
    out: F = np.hypot(np.maximum(e, 0.0), off) + np.minimum(e, 0.0)
    return out


def cone(p: F, a: tuple[float, float, float], b: tuple[float, float, float], ra: float, rb: float) -> F:
    """A capsule tapering from radius ``ra`` at ``a`` to ``rb`` at ``b`` (approximate)."""
    pa = p - np.asarray(a)
    ba = np.asarray(b) - np.asarray(a)
    h = np.clip(pa @ ba / float(ba @ ba), 0.0, 1.0)
    out: F = np.linalg.norm(pa - h[:, None] * ba, axis=1) - (ra + (rb - ra) * h)
    return out


TUFTS = (  # volume: a rounded crown, fullness over the temples, the back and the nape
    ((0.0, 0.8, -0.2), (0.62, 0.3, 0.53)),
    ((0.0, 0.3, -0.5), (0.6, 0.5, 0.29)),
    ((0.0, -0.1, -0.5), (0.56, 0.32, 0.23)),
    ((-0.54, 0.42, -0.12), (0.36, 0.4, 0.54)),
    ((0.54, 0.42, -0.12), (0.36, 0.4, 0.54)),
    # the top's shoulders: without them the top narrowed from the temples like a gable
    ((-0.36, 0.76, -0.1), (0.36, 0.3, 0.55)),
    ((0.36, 0.76, -0.1), (0.36, 0.3, 0.55)),
)


CROWN = L.HAIR_CROWN
CLUMPS = 11  # clumps round the head
CLUMP_DEPTH = 0.04  # how deep the grooves between clumps are cut


LAYER_Y = 0.02  # at the back, where the upper locks end over a lower layer
LAYER_STEP = 0.01  # how far the lower layer lies under the upper


def _clump_wave(p: F) -> tuple[F, F]:
    """The upper layer's clump wave (0 in its grooves, 1 on its crests) and how much of the
    lower layer shows (0 above LAYER_Y and at the front, 1 below it at the back)."""
    dx, dz = p[:, 0] - CROWN[0], p[:, 2] - CROWN[2]
    rho = np.hypot(dx, dz)
    phi = np.arctan2(dx, dz)
    # unevenly spaced (a low harmonic in the phase), so the locks are not a melon's ribs
    wave = 0.5 + 0.5 * np.cos(CLUMPS * phi + 1.5 * rho + 0.8 * np.sin(2.0 * phi + 0.7))
    # the upper locks' tips hang lower at their crests, so their ends are rounded, not a line
    tip_y = LAYER_Y - 0.07 * (np.sqrt(wave) - 0.5)
    lower = smoothstep(tip_y + 0.03, tip_y - 0.03, p[:, 1]) * smoothstep(0.05, -0.35, p[:, 2])
    return wave, lower


def clump_ridge(p: F) -> F:
    """0 in the grooves between clumps of hair, 1 on their crests; the clumps radiate from
    the crown with a slight twist, so the hair reads as combed locks rather than a cap. At
    the back a lower layer of locks, between the upper ones (half a period across), shows
    below their tips."""
    wave, lower = _clump_wave(p)
    dx, dz = p[:, 0] - CROWN[0], p[:, 2] - CROWN[2]
    # the grooves fade out well before the whorl, where they would crowd into a tread
    # pattern after decimation (seen from behind)
    fade = smoothstep(0.15, 0.55, np.hypot(dx, dz))
    layered = np.sqrt(wave) * (1.0 - lower) + np.sqrt(1.0 - wave) * lower
    out: F = layered * fade + (1.0 - fade)
    return out


FRINGE_EDGE = 0.045  # how far the fringe's edge stands off the forehead
TEMPLE_EDGE = 0.022  # and the hair's edge at the temples and the sideburns
SIDEBURN_DROP = 0.24  # how much lower the hairline runs round the ears (the sideburns' bottom)
# radians round the head from the front: where the sideburn's front edge runs down (steep, so
# it is an edge, not a diagonal), and where, behind the ear, the drop gives way to the nape's
SIDEBURN_FRONT, SIDEBURN_BACK = (1.22, 1.36), (2.05, 1.85)


def off_axis(p: F) -> F:
    """0 near the head's vertical axis (over the top), 1 from the hairline's distance out: the
    weight of what is told by the angle round the head (front, temples), which turns fast near
    the axis. Unweighted, the front's extra thickness ran along the top's middle as a narrow
    ridge, and the crown rose to a point (front view, and the nod's)."""
    out: F = smoothstep(0.3, 0.6, np.hypot(p[:, 0], p[:, 2]))
    return out


def fringe_front(p: F) -> F:
    """1 over the forehead, fading out towards the temples: where the fringe's edge stands off."""
    front = np.clip(np.cos(np.arctan2(p[:, 0], p[:, 2])), 0, 1)
    out: F = smoothstep(0.55, 0.85, front) * smoothstep(0.1, 0.3, p[:, 1]) * off_axis(p)
    return out


def temple_side(p: F) -> F:
    """1 over the temples and the sideburns, 0 at the front and behind the ears."""
    a = np.abs(np.arctan2(p[:, 0], p[:, 2]))
    out: F = smoothstep(0.75, 1.05, a) * smoothstep(1.6, 1.45, a) * off_axis(p)
    return out


NAPE_RAMP = 0.2  # how much taller the hair's thickness ramp is at the nape than at the sides


def scalp(p: F) -> F:
    """What the hair lies on: the cranium, joined to the neck's back as the skin is, so that at
    the nape the hair follows the neck down and thins out on it (on the cranium alone it
    stopped under the skull in a horizontal cut over a vertical wall, seen in profile)."""
    return smin(cranium(p), capsule(p, *NECK_AXIS, NECK_RADIUS), 0.15)  # the neck's column


def hair(p: F) -> F:
    """Hair volume: a cap thickening towards the crown and a side-swept fringe, cut into
    clumps radiating from the crown."""
    h = hair_height(p)
    # Thickness grows smoothly from nothing at the hairline, so that the hairline is a
    # clean colour edge rather than a shelf (shelves decimate into a ragged zigzag).
    front = np.clip(np.cos(np.arctan2(p[:, 0], p[:, 2])), 0, 1) ** 2 * off_axis(p)
    # a smoothstep, narrower at the front and longer at the nape, where the hair thins out
    # into the neck instead of ending in a wall
    back = np.clip(-np.cos(np.arctan2(p[:, 0], p[:, 2])), 0, 1) ** 2
    g = np.clip((p[:, 1] - h) / (0.16 - 0.06 * front + NAPE_RAMP * back), 0.0, 1.0)
    grow = g * g * (3.0 - 2.0 * g)
    # fuller over the forehead: the fringe stands off the brow in a soft roll
    thick = (0.035 + 0.07 * smoothstep(0.2, 1.0, p[:, 1]) + 0.06 * front * smoothstep(0.3, 0.7, p[:, 1])) * grow
    # the fringe's edge stands off the forehead: at the front the hair starts a few millimetres
    # thick (a steep ramp, rounded by the union with the skin) instead of from nothing
    edge = FRINGE_EDGE * fringe_front(p) + TEMPLE_EDGE * temple_side(p)
    thick = thick + edge * smoothstep(0.0, 0.012, p[:, 1] - h)
    cap = scalp(p) - thick
    for c, r in TUFTS:
        cap = smin(cap, ellipsoid(p, c, r) + 0.1 * (1 - grow), 0.12)
    lower = _clump_wave(p)[1]
    out: F = cap + (CLUMP_DEPTH * (1.0 - clump_ridge(p)) + LAYER_STEP * lower) * grow
    # and no hair's volume within 4 mm of an ear's outline (the temples' tufts had reached down
    # over the ears' tops)
    return smax(out, EAR_HAIR_GAP + 0.01 - ear_clearance(p), 0.02)


def mouth_opening(p: F) -> F:
    slit = ellipsoid(_curved(p), (0.0, L.MOUTH_Y, L.MOUTH_Z), (L.MOUTH_HALF_WIDTH, 0.009, 0.22))
    cavity = ellipsoid(p, (0.0, L.MOUTH_Y - 0.03, 0.42), (0.21, 0.17, 0.3))
    return smin(slit, cavity, 0.05)


EYE_CUT_DEPTH = 0.05  # beyond the eyeball: how deep the eye openings are cut
EYE_CUT_MARGIN_DEG = 3.0  # how far the skin's opening lies outside the open lids' edges


def eye_dimples(p: F) -> F:
    """The eye openings: for each eye, the almond between the open lids' edges (seen from the
    eye centre, a little wider), cut to just beyond the eyeball. The skin itself frames the eye,
    so the lid shells stay under the skin except in the opening (no ring of lid round the eye)."""
    from ruth_engine.face.build.parts import BETA_INNER, BETA_OUTER, _lid_frame, lid_edge, lid_opening

    d = np.full(len(p), 10.0)
    for c in L.EYE_CENTRES:
        side = -1 if c[0] < 0 else 1
        q = (p - np.asarray(c)) @ _lid_frame(side)
        r = np.maximum(np.linalg.norm(q, axis=1), 1e-9)
        beta = np.degrees(np.arccos(np.clip(side * q[:, 0] / r, -1.0, 1.0)))
        alpha = np.degrees(np.arctan2(q[:, 1], q[:, 2]))
        up, lo = lid_edge(beta, True), lid_edge(beta, False)
        ang = np.maximum(np.maximum(lo - alpha, alpha - up), np.maximum(BETA_OUTER - beta, beta - BETA_INNER))
        # wider than the open lids in the middle, narrower at the corners, so the skin closes
        # over the lids' corners in a rounded end rather than a thin slot
        s = lid_opening(beta)
        ang = ang - (EYE_CUT_MARGIN_DEG + 1.5) * s + 1.5
        wedge = np.radians(ang) * r * np.maximum(np.sin(np.radians(beta)), 0.3)
        ball = r - (L.EYE_RADIUS + EYE_CUT_DEPTH)
        d = np.minimum(d, np.maximum(wedge, ball))
    return d


def solid(p: F) -> F:
    """Skin and hair, with no openings: used to tell the inside of the mouth by depth."""
    return smin(bald(p), hair(p), 0.04)


def skin(p: F) -> F:
    d = smax(solid(p), -eye_dimples(p), 0.025)
    return smax(d, -mouth_opening(p), 0.012)
