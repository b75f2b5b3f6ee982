// surface.frag: the model's fragment shader. Gouraud picks the interpolated front or back
// colour; phong and flat evaluate lighting.glsl per fragment (flat with the face normal);
// toon picks a band per fragment; constant draws one colour (the benchmark's floor); the
// G-buffer writes world position and facing, normal, colour, and object position with the
// triangle's index (gl_PrimitiveID), all float32: for the GPU-vs-core tests and the probe.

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
in vec3 v_object;
layout(location = 1) out vec4 g_normal;
layout(location = 2) out vec4 g_color;
layout(location = 3) out vec4 g_object;  // float holds a triangle index exactly below 2^24
#endif

#ifdef SHADING_CONSTANT
uniform vec4 constant_color;
#endif

void main() {
#if defined(SHADING_GOURAUD)
    frag_color = gl_FrontFacing ? v_front_color : v_back_color;
#elif defined(SHADING_TOON)
    frag_color = toon(v_position, v_normal, gl_FrontFacing, v_color);
#elif defined(GBUFFER)
    frag_color = vec4(v_position, gl_FrontFacing ? 1.0 : -1.0);
    g_normal = vec4(v_normal, 1.0);
    g_color = v_color;
    g_object = vec4(v_object, float(gl_PrimitiveID));
#elif defined(SHADING_CONSTANT)
    frag_color = constant_color;
#else
    frag_color = lighting(v_position, v_normal, gl_FrontFacing, v_color);
#endif
}
