// surface.frag: the model's fragment shader. Gouraud picks the interpolated front or back
// colour; phong and flat evaluate lighting.glsl per fragment (flat with the face normal);
// toon picks a band per fragment; constant draws one colour (the benchmark's floor); the
// G-buffer writes world position and facing, normal, colour, and object position with the
// triangle's index (gl_PrimitiveID), all float32: for the GPU-vs-core tests and the probe.
// With EXACT_SURFACE (phong, toon and their G-buffer and floor) the point, normal and facing
// are the exact surface's where this fragment's ray meets it (exact.glsl), not the mesh's; the
// G-buffer's object position is then the exact point's, its triangle index -1.

out vec4 frag_color;

#ifdef SHADING_GOURAUD
in vec4 v_front_color;
in vec4 v_back_color;
#else
in vec3 v_position;
#ifdef SHADING_FLAT
flat in vec3 v_normal;
#else
in vec3 v_normal;
#endif
in vec4 v_color;
#endif

#if defined(SHADING_PHONG) || defined(SHADING_FLAT) || defined(SHADING_TOON)
#include "lighting.glsl"
#endif

#if defined(GBUFFER) || defined(EXACT_SURFACE)
in vec3 v_object;
#endif

#ifdef GBUFFER
layout(location = 1) out vec4 g_normal;
layout(location = 2) out vec4 g_color;
layout(location = 3) out vec4 g_object;  // float holds a triangle index exactly below 2^24
#endif

#ifdef SHADING_CONSTANT
uniform vec4 constant_color;
#endif

#ifdef EXACT_SURFACE
#include "exact.glsl"
#endif

void main() {
#if defined(SHADING_GOURAUD)
    frag_color = gl_FrontFacing ? v_front_color : v_back_color;
#else
    vec3 P = v_position;
    vec3 N = v_normal;
    bool front = gl_FrontFacing;
#ifdef EXACT_SURFACE
    vec3 exact_object;
    if (!exact_surface(v_position, P, N, front, exact_object)) discard;
#endif
#if defined(SHADING_TOON)
    frag_color = toon(P, N, front, v_color);
#elif defined(GBUFFER)
    frag_color = vec4(P, front ? 1.0 : -1.0);
    g_normal = vec4(N, 1.0);
    g_color = v_color;
#ifdef EXACT_SURFACE
    g_object = vec4(exact_object, -1.0);  // no triangle: the exact surface has none
#else
    g_object = vec4(v_object, float(gl_PrimitiveID));
#endif
#elif defined(SHADING_CONSTANT)
    frag_color = constant_color;
#else
    frag_color = lighting(P, N, front, v_color);
#endif
#endif
}
