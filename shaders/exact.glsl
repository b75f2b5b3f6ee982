// exact.glsl: the exact sphere or torus, per fragment, over a convex proxy mesh. Provides
// exact_surface(): where this fragment's ray from the eye meets the true surface, with the
// exact point, normal, facing and depth. Included by surface.frag when EXACT_SURFACE is
// defined, with EXACT_SPHERE or EXACT_TORUS (pv112demo/gpu/programs.py; the proxies and why
// only their back faces are drawn: pv112demo/exact.py). Everything is in object space, where
// the shapes are fixed (TORUS_RING_RADIUS, TORUS_TUBE_RADIUS from pv112demo/meshes.py), so
// any model matrix works, a scaled one too.
//
// Numbers: the ray starts at the proxy point this fragment lies on (|o| about 1 whatever the
// camera's distance; starting at an eye 1e6 away would leave float32 no digits for the
// surface) and is parametrized p(s) = o + s d, |d| = 1, d pointing away from the eye: the
// surface lies at s < 0. The proxy point comes interpolated in object space from the vertex
// shader (exact: the model matrix is affine) and the eye there from the CPU. Roots come from a closed form (a stable quadratic; the torus's
// quartic by Ferrari's method) and are then polished by Newton steps on the surface's own
// equation, so that each has float32's precision where the closed form's cancellations left
// less. The root nearest to the eye that is in front of it and inside the depth range wins.

uniform mat3 normal_matrix;   // inverse transpose of model's 3x3 (surface.vert's)
uniform mat4 view_projection; // (surface.vert's)
uniform vec3 view_eye;        // the eye of the camera drawing this view, world
uniform vec3 object_eye;      // the same eye in object space (inverse model matrix, on the CPU)
// (v_object: this fragment's proxy point in object space, surface.frag's input.)

#ifdef EXACT_TORUS
const int EXACT_NEWTON_STEPS = 2;
#else
const int EXACT_NEWTON_STEPS = 0;  // the stable quadratic's roots are as good as float32 gets
#endif
const float NO_ROOT = 1e30;

#ifdef EXACT_SPHERE
// Roots of |o + s d|^2 = 1, ascending (NO_ROOT where there are fewer). q = -(b + sign(b)
// sqrt(h)) keeps both free of cancellation (their product is c).
vec4 surface_roots(vec3 o, vec3 d) {
    float b = dot(o, d);
    float c = dot(o, o) - 1.0;
    float h = b * b - c;
    if (h < 0.0) return vec4(NO_ROOT);
    float q = -(b + (b < 0.0 ? -1.0 : 1.0) * sqrt(h));
    if (q == 0.0) return vec4(0.0, NO_ROOT, NO_ROOT, NO_ROOT);  // tangent at o itself
    float r = c / q;
    return vec4(min(q, r), max(q, r), NO_ROOT, NO_ROOT);
}

// f(p) = |p|^2 - 1 and its derivative along d, for Newton.
vec2 surface_f(vec3 p, vec3 d) {
    return vec2(dot(p, p) - 1.0, 2.0 * dot(p, d));
}

vec3 surface_normal(vec3 p) {
    return p;
}
#endif

#ifdef EXACT_TORUS
const float TR = TORUS_RING_RADIUS;
const float Tr = TORUS_TUBE_RADIUS;

// f(p) = (|p|^2 + R^2 - r^2)^2 - 4 R^2 (x^2 + y^2): the torus about z; negative inside.
vec2 surface_f(vec3 p, vec3 d) {
    float k = dot(p, p) + TR * TR - Tr * Tr;
    float f = k * k - 4.0 * TR * TR * dot(p.xy, p.xy);
    float df = 4.0 * k * dot(p, d) - 8.0 * TR * TR * dot(p.xy, d.xy);
    return vec2(f, df);
}

// Away from the ring's centre circle (better conditioned than the polynomial's gradient).
vec3 surface_normal(vec3 p) {
    float rho = length(p.xy);
    vec2 c = rho > 0.0 ? p.xy * (TR / rho) : vec2(TR, 0.0);
    return p - vec3(c, 0.0);
}

// The real roots of s^4 + a s^3 + b s^2 + c s + e = 0, ascending (NO_ROOT where there are
// fewer), by Ferrari: s = y - a/4 gives y^4 + P y^2 + Q y + R = 0; with m the largest root of
// the resolvent cubic m^3 + P m^2 + (P^2/4 - R) m - Q^2/8 = 0 it is the product of
// y^2 - sqrt(2m) y + (P/2 + m + Q / (2 sqrt(2m))) and y^2 + sqrt(2m) y + (P/2 + m - ...).
vec4 quartic_roots(float a, float b, float c, float e) {
    float a4 = a * 0.25;
    float a2 = a4 * a4;
    float P = b - 6.0 * a2;
    float Q = c - a4 * (2.0 * b - 8.0 * a2);
    float R = e - a4 * (c - a4 * (b - 3.0 * a2));
    float c2 = P, c1 = 0.25 * P * P - R, c0 = -0.125 * Q * Q;
    // The resolvent's largest root: Cardano with m = t - c2/3, t^3 + pp t + qq = 0.
    float third = c2 / 3.0;
    float pp = c1 - c2 * third;
    float qq = c0 - third * (c1 - 2.0 * third * third);
    float m;
    float disc = 0.25 * qq * qq + pp * pp * pp / 27.0;
    if (disc >= 0.0) {
        float sq = sqrt(disc);
        float u = -0.5 * qq + (qq <= 0.0 ? sq : -sq);  // no cancellation
        float cu = sign(u) * pow(abs(u), 1.0 / 3.0);
        m = cu - (cu != 0.0 ? pp / (3.0 * cu) : 0.0) - third;
    } else {  // three real roots: the trigonometric form's largest
        float r = sqrt(-pp / 3.0);
        m = 2.0 * r * cos(acos(clamp(-0.5 * qq / (r * r * r), -1.0, 1.0)) / 3.0) - third;
    }
    // One Newton step on the resolvent (its largest root is simple unless Q = 0).
    float dg = (3.0 * m + 2.0 * c2) * m + c1;
    if (dg != 0.0) m -= (((m + c2) * m + c1) * m + c0) / dg;
    m = max(m, 0.0);
    float sm = sqrt(2.0 * m);
    float half_q = sm > 1e-12 ? Q / (2.0 * sm) : 0.0;
    float extra = sm > 1e-12 ? 0.0 : sqrt(max(0.25 * P * P - R, 0.0));  // biquadratic
    vec4 r = vec4(NO_ROOT);
    for (int k = 0; k < 2; ++k) {
        float sgn = k == 0 ? 1.0 : -1.0;
        float B = -sgn * sm;
        float C = 0.5 * P + m + sgn * (half_q + extra);
        float h = 0.25 * B * B - C;
        if (h < 0.0) continue;
        float qv = -0.5 * B + (B > 0.0 ? -sqrt(h) : sqrt(h));  // the larger, no cancellation
        float y1 = qv != 0.0 ? C / qv : 0.0;
        vec2 pair = vec2(min(qv, y1), max(qv, y1)) - a4;
        if (k == 0) r.xy = pair; else r.zw = pair;
    }
    // Ascending: the two sorted pairs merged.
    vec2 lo = min(r.xy, r.zw), hi = max(r.xy, r.zw);   // lo.x, hi.y: the ends
    return vec4(lo.x, min(lo.y, hi.x), max(lo.y, hi.x), hi.y);
}

// Whether the ray can meet the torus at all, cheaply: within the slab |z| <= r (where the
// torus lies) its distance from the axis must reach the tube, [R - r, R + r]. It is a
// quadratic in s, whose maximum over an interval is at an end. Rays through the hole and
// past the proxy's corners (a third of the proxy's pixels) skip the quartic.
bool may_hit(vec3 o, vec3 d) {
    float lo = -4.0, hi = 0.5;  // beyond the proxy's chord there is nothing (|o|, |p| < 1.3)
    if (abs(d.z) > 1e-7) {
        float a = (-Tr - o.z) / d.z, b = (Tr - o.z) / d.z;
        lo = max(lo, min(a, b));
        hi = min(hi, max(a, b));
    } else if (abs(o.z) > Tr) {
        return false;
    }
    if (lo > hi) return false;
    float A = dot(d.xy, d.xy), B = dot(o.xy, d.xy), C = dot(o.xy, o.xy);
    float r_lo = (A * lo + 2.0 * B) * lo + C;
    float r_hi = (A * hi + 2.0 * B) * hi + C;
    float s_min = A > 0.0 ? clamp(-B / A, lo, hi) : lo;
    float r_min = (A * s_min + 2.0 * B) * s_min + C;
    float inner = TR - Tr, outer = TR + Tr;
    // A little slack: the quartic and Newton decide at the tube's very edge.
    return max(r_lo, r_hi) >= inner * inner * 0.999 && r_min <= outer * outer * 1.001;
}

vec4 surface_roots(vec3 o, vec3 d) {
    if (!may_hit(o, d)) return vec4(NO_ROOT);
    // |p|^2 = s^2 + 2 n s + m; the torus's quartic in s (p = o + s d, |d| = 1):
    // (s^2 + 2 n s + 2 k)^2 + 4 R^2 (o.z + s d.z)^2 - 4 R^2 r^2 = 0, k = (m - R^2 - r^2) / 2.
    float m = dot(o, o);
    float n = dot(o, d);
    float k = 0.5 * (m - TR * TR - Tr * Tr);
    float R2 = TR * TR;
    float a = 4.0 * n;
    float b = 4.0 * (n * n + k + R2 * d.z * d.z);
    float c = 8.0 * (n * k + R2 * o.z * d.z);
    float e = 4.0 * (k * k + R2 * o.z * o.z - R2 * Tr * Tr);
    return quartic_roots(a, b, c, e);
}
#endif

// Newton from a closed-form root: the root of the surface's own equation nearest to it. A
// step is at most EXACT_NEWTON_REACH: at a double root (a grazing ray) f' vanishes, and the
// closed form's root is then as good as float32 can tell.
const float EXACT_NEWTON_REACH = 1e-3;

float polish(vec3 o, vec3 d, float s) {
    for (int i = 0; i < EXACT_NEWTON_STEPS; ++i) {
        vec2 f = surface_f(o + s * d, d);
        if (f.y == 0.0) break;
        s -= clamp(f.x / f.y, -EXACT_NEWTON_REACH, EXACT_NEWTON_REACH);
    }
    return s;
}

// This fragment's point on the exact surface: world position, normal (outward, any length, as
// a mesh's interpolated one), facing (the ray meets the outside), the point in object space,
// and gl_FragDepth written; false: the ray misses (discard the fragment).
bool exact_surface(vec3 proxy_world, out vec3 P, out vec3 N, out bool front,
                   out vec3 object_point) {
    vec3 o = v_object;
    vec3 d = o - object_eye;
    float reach = length(d);  // the eye is at s = -reach
    d /= reach;
    vec4 roots = surface_roots(o, d);
    for (int i = 0; i < 4; ++i) {
        if (roots[i] >= NO_ROOT) break;
        float s = polish(o, d, roots[i]);
        if (!(s > -reach)) continue;  // behind the eye (or NaN)
        // The model matrix is affine: o + s d maps to the proxy point plus the same fraction
        // of the world ray (no matrix product per fragment).
        P = proxy_world + (s / reach) * (proxy_world - view_eye);
        vec4 clip = view_projection * vec4(P, 1.0);
        float depth = clip.z / clip.w;
        if (!(clip.w > 0.0 && depth >= -1.0 && depth <= 1.0)) continue;  // near / far clipped
        object_point = o + s * d;
        vec3 n_obj = surface_normal(object_point);
        front = dot(n_obj, d) < 0.0;
        // Not normalized (as a mesh's interpolated normal is not): lighting.glsl's
        // safe_normalize does it, scaled first, so a tiny model's huge normal matrix cannot
        // overflow float32 there either.
        N = normal_matrix * n_obj;
        gl_FragDepth = 0.5 * depth + 0.5;
        return true;
    }
    return false;
}
