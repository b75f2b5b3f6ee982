// surface.frag: the model's fragment shader. Gouraud picks the interpolated front or back
// colour; phong and flat evaluate lighting.glsl per fragment (flat with the face normal);
// toon picks a band per fragment; constant draws one colour (the benchmark's floor); the
// G-buffer writes world position, normal and colour (float32) for the GPU-vs-core test.
// With EXACT_SURFACE (phong, toon and their G-buffer and floor) the point, normal and facing
// are the exact surface's where this fragment's ray meets it (exact.glsl), not the mesh's.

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

#ifdef GBUFFER
layout(location = 1) out vec4 g_normal;
layout(location = 2) out vec4 g_color;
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
    if (!exact_surface(v_position, P, N, front)) discard;
#endif
#if defined(SHADING_TOON)
    frag_color = toon(P, N, front, v_color);
#elif defined(GBUFFER)
    frag_color = vec4(P, front ? 1.0 : -1.0);
    g_normal = vec4(N, 1.0);
    g_color = v_color;
#elif defined(SHADING_CONSTANT)
    frag_color = constant_color;
#else
    frag_color = lighting(P, N, front, v_color);
#endif
#endif
}
