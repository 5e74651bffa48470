"""GLSL for the head: per-material colours from signed fields, soft wrapped lighting.

A warm key from above left, a cool fill from the right, a rim from behind. The fill and
the rim follow the camera; the key (``u_key``, lighting.key_light) is partly fixed in the
scene, so that a three-quarter view and a profile are modelled by it (lit from the face's
front, the far cheek in soft shade) instead of lit flat from where they are seen, while the
front view keeps the portrait key exactly. The hair (the skin's hair field) has a strand
sheen (Kajiya-Kay: highlights across strands that run from the crown, ``u_crown``) and is
darker in the grooves between its clumps; the spare field darkens hollows (the ears' bowls,
the hair's grooves) that the coarse mesh cannot shade by itself. Normals are used as given:
the mesh is wound outward, so nothing is flipped here.
"""

VERTEX = """
#version 330
uniform mat4 u_view;
uniform mat4 u_proj;
in vec3 in_pos;
in vec3 in_normal;
in vec4 in_f0;
in vec4 in_f1;
out vec3 v_pos;
out vec3 v_normal;
out vec4 v_f0;
out vec4 v_f1;
void main() {
    vec4 p = u_view * vec4(in_pos, 1.0);
    v_pos = p.xyz;
    v_normal = mat3(u_view) * in_normal;
    v_f0 = in_f0;
    v_f1 = in_f1;
    gl_Position = u_proj * p;
}
"""

# One source, compiled once per part (``fragment(part)`` defines PART): llvmpipe runs every
# branch of an `if` under a lane mask, so one shader for all parts would pay for the iris,
# the lashes and the catchlights on every skin pixel. The renderer draws each part's
# triangles with its own program.
FRAGMENT = """
#version 330
#ifndef PART
#define PART 0
#endif
#define HAIR_PART 6
in vec3 v_pos;
in vec3 v_normal;
in vec4 v_f0;  // lip, inner, hair, cloth
in vec4 v_f1;  // blush, iris, lash, shade (hollows)
uniform vec3 u_key;  // the key light's direction, view space, unit
uniform vec3 u_crown;  // the hair's whorl, view space
out vec4 f_color;

const vec3 SKIN = vec3(0.88, 0.65, 0.50);
const vec3 LIP = vec3(0.80, 0.47, 0.45);
const vec3 BLUSH = vec3(0.93, 0.58, 0.52);
const vec3 HAIR = vec3(0.25, 0.16, 0.11);
const vec3 CLOTH = vec3(0.22, 0.47, 0.56);
const vec3 MOUTH = vec3(0.36, 0.08, 0.10);
const vec3 SCLERA = vec3(0.97, 0.96, 0.94);
const vec3 IRIS_OUT = vec3(0.24, 0.15, 0.09);
const vec3 IRIS_IN = vec3(0.52, 0.36, 0.18);
const vec3 PUPIL = vec3(0.03, 0.02, 0.02);
const vec3 LASH = vec3(0.12, 0.08, 0.07);
const vec3 TEETH = vec3(0.96, 0.94, 0.87);
const vec3 TONGUE = vec3(0.76, 0.30, 0.36);  // deeper than the lips: a tongue tip reads

float edge(float f) {
    float w = max(fwidth(f), 1e-5);
    return smoothstep(-w, w, f);
}

void material(out vec3 albedo, out float spec, out float shine, out float warm, out float hair) {
    spec = 0.06; shine = 9.0; warm = 0.0; hair = 0.0;
#if PART == 0 || PART == HAIR_PART
    albedo = mix(SKIN, BLUSH, clamp(v_f1.x, 0.0, 1.0) * 0.35);
#if PART == 0
    float lip = edge(v_f0.x);
    albedo = mix(albedo, LIP, lip);
    spec = mix(spec, 0.25, lip); shine = mix(shine, 30.0, lip);
    float inner = edge(v_f0.y);
    float depth = max(v_f0.y, 0.0);
    albedo = mix(albedo, MOUTH * exp(-depth * 12.0), inner);
    spec *= 1.0 - inner;
    float cloth = edge(v_f0.w);
    albedo = mix(albedo, CLOTH, cloth);
    albedo *= 1.0 - 0.35 * clamp(v_f1.w, 0.0, 1.0);  // hollows (the ears' bowls)
    warm = (1.0 - inner) * (1.0 - cloth);
#else
    hair = edge(v_f0.z);
    albedo = mix(albedo, HAIR, hair);
    // hair takes its highlight from the strand sheen (main), not from the skin's lobe
    spec = mix(spec, 0.02, hair);
    albedo *= 1.0 - mix(0.35, 0.5, hair) * clamp(v_f1.w, 0.0, 1.0);  // hollows and grooves
    warm = 1.0 - hair;
#endif
#elif PART == 1
    float iris = edge(v_f1.y);
    float pupil = edge(v_f1.y - 22.0);
    float t = clamp(v_f1.y / 22.0, 0.0, 1.0);
    vec3 ic = mix(IRIS_OUT, IRIS_IN, smoothstep(0.1, 0.9, t));
    // a dark limbal ring at the iris edge and soft bands across the iris: iris detail
    ic *= mix(0.55, 1.0, smoothstep(0.0, 0.25, t)) * (0.92 + 0.08 * cos(v_f1.y * 0.9));
    albedo = mix(mix(SCLERA, ic, iris), PUPIL, pupil);
    spec = 1.0; shine = 45.0;  // a catchlight on the cornea
#elif PART == 2
    float lash = edge(v_f1.z);
    albedo = mix(SKIN, LASH, lash);
    warm = 1.0 - lash;
#elif PART == 3
    albedo = TEETH; spec = 0.3; shine = 40.0;
#elif PART == 4
    albedo = TONGUE; spec = 0.2; shine = 25.0;
#else
    albedo = HAIR * 0.9;
#endif
}

void main() {
    vec3 n = normalize(v_normal);
    vec3 v = normalize(-v_pos);
    vec3 albedo; float spec; float shine;
    float warm; float hair;
    material(albedo, spec, shine, warm, hair);
    // unit light directions (fill right, rim behind, folded at compile time; the key a uniform)
    vec3 KEY = u_key;
    const vec3 FILL = vec3(0.79603, -0.09950, 0.59702);
    const vec3 RIM = vec3(0.30305, 0.50508, -0.80812);
    float nk = dot(n, KEY);
    float kw = max(nk * (1.0 / 1.5) + (0.5 / 1.5), 0.0);
    vec3 light = vec3(0.85, 0.816, 0.765) * kw
               + vec3(0.2625, 0.287, 0.35) * max(dot(n, FILL) * (1.0 / 1.6) + (0.6 / 1.6), 0.0)
               + vec3(0.30, 0.30, 0.32);
#if PART == 0 || PART == 2 || PART == HAIR_PART
    // subsurface-like warmth: where the wrapped key reaches past the plain terminator, skin
    // glows a little red instead of greying (light scattered under the skin)
    light += (warm * (kw - max(nk, 0.0))) * vec3(0.30, 0.07, 0.03);
#endif
    vec3 c = albedo * light;
    // the specular lobe (and the cornea's catchlight) as powers of one log2(n.h)
    float nh = max(dot(n, normalize(KEY + v)), 1e-6);
    float lh = log2(nh);
#if PART == 0 || PART == 2 || PART == HAIR_PART
    // a soft second lobe: skin's sheen, narrower and faint (soft specular, not vinyl);
    // n.h^40 by squaring, one exp2 fewer
    float p40 = nh * nh;
    p40 *= p40 * nh;  // ^5
    p40 *= p40;
    p40 *= p40;
    p40 *= p40;
    c += (spec * exp2(shine * lh) + warm * 0.045 * p40) * vec3(1.0, 0.97, 0.92);
#else
    c += (spec * exp2(shine * lh)) * vec3(1.0, 0.97, 0.92);
#endif
#if PART == HAIR_PART
    // the hair's strand sheen (Kajiya-Kay): strands run from the crown down over the head;
    // a bright narrow highlight shifted towards the tips and a broader one tinted by the hair,
    // both weaker in the grooves between clumps
    vec3 d = v_pos - u_crown;
    vec3 tn = d - n * dot(n, d);
    vec3 hv = normalize(KEY + v);
    float dn = dot(n, hv);
    float t1 = dot(tn, hv) * inversesqrt(max(dot(tn, tn), 1e-8));
    float s1 = 1.0 - (t1 - 0.12 * dn) * (t1 - 0.12 * dn);
    float s2 = 1.0 - (t1 + 0.2 * dn) * (t1 + 0.2 * dn);
    s1 = max(s1, 0.0); s1 *= s1; s1 *= s1; s1 *= s1; s1 *= s1; s1 *= s1;  // ^32, sin^64
    s2 = max(s2, 0.0); s2 *= s2; s2 *= s2; s2 *= s2;  // ^8, sin^16
    float lit = smoothstep(-0.1, 0.4, nk) * (1.0 - 0.7 * clamp(v_f1.w, 0.0, 1.0));
    c += (hair * lit) * (0.09 * s1 * vec3(1.0, 0.95, 0.86) + 0.14 * s2 * HAIR * vec3(1.6, 1.4, 1.2));
#endif
#if PART == 1
    // a crisp catchlight on the cornea, and a faint one from the fill
    c += 1.1 * exp2(500.0 * lh) + 0.35 * pow(max(dot(n, normalize(FILL + v)), 0.0), 300.0);
#endif
    float f = 1.0 - max(dot(n, v), 0.0);
    c += (0.35 * f * f * f * max(dot(n, RIM) * (1.0 / 1.3) + (0.3 / 1.3), 0.0)) * vec3(0.9, 0.95, 1.0);
    // c^(1/1.1), the display curve, as a fit in sqrt(c), c, c^2 (within 1/255 on 0..1.3)
    c = max(c, 0.0);
    f_color = vec4(0.094047 * sqrt(c) + c * (0.954343 - 0.047569 * c), 1.0);
}
"""

PARTS = 6  # Part.SKIN .. Part.BROW
# The skin's triangles that the hair's colour reaches are drawn with a program of their own (the
# skin's with the hair's terms, without the lips', the mouth's and the clothes'): the strand
# sheen is paid for on the hair's pixels only, and the rest of the skin's program is lighter.
HAIR_PROGRAM = 6
PROGRAMS = 7


def fragment(part: int) -> str:
    """FRAGMENT for the triangles of one part (ruth_engine.face.model.Part)."""
    return FRAGMENT.replace("#version 330\n", f"#version 330\n#define PART {int(part)}\n", 1)


# The backdrop: a vertical gradient with a soft vignette, evaluated per vertex on a coarse
# grid (BACKDROP_GRID) and interpolated, so each pixel costs one varying and no arithmetic;
# drawn after the head at the far plane, so the depth test drops every hidden pixel early.
BACKDROP_GRID = (16, 12)

BACKDROP_VERTEX = """
#version 330
in vec2 in_xy;
out vec3 v_color;
void main() {
    float t = 0.5 + 0.5 * in_xy.y;
    vec3 c = mix(vec3(0.60, 0.66, 0.72), vec3(0.86, 0.89, 0.92), t);
    vec2 q = in_xy * vec2(0.7, 0.5);
    v_color = c * (1.0 - 0.18 * dot(q, q));
    gl_Position = vec4(in_xy, 0.9999, 1.0);
}
"""

BACKDROP_FRAGMENT = """
#version 330
in vec3 v_color;
out vec4 f_color;
void main() { f_color = vec4(v_color, 1.0); }
"""
