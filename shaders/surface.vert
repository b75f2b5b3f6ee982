// surface.vert: the model's vertex shader for every shading mode. Gouraud lights each vertex
// here (front and back colour, as fixed-function GL does with two-sided lighting); the
// per-fragment modes (phong, flat, toon) and the G-buffer pass the world position and normal
// on; the G-buffer also the object-space position (the probe solves the triangle's barycentric
// weights from it), and so does an exact surface (exact.glsl starts its ray there). Defines:
// SHADING_GOURAUD | SHADING_PHONG | SHADING_FLAT | SHADING_TOON | SHADING_CONSTANT | GBUFFER,
// EXACT_SURFACE, LAB_PREVIEW (the shader lab's reference while a slider is dragged: the normal
// normalized per vertex, as the lab's slide 23 vertex shader does; lighting.glsl: the driver's
// pow(0, 0), as a student's shader has it), plus features.glsl's.

// The attributes' locations are the lecture's (slides 5-6: the normal is attribute 2); the
// command window's modern form (pv112demo/modern.py) shows glVertexAttribPointer(2, ...).
layout(location = 0) in vec3 in_position;
layout(location = 2) in vec3 in_normal;
#if COLOR_ATTRIBUTE
layout(location = 1) in vec4 in_color;
#endif

uniform mat4 model;          // object -> world
uniform mat3 normal_matrix;  // inverse transpose of model's 3x3, computed on the CPU
uniform mat4 view_projection;

#ifdef SHADING_GOURAUD
#include "lighting.glsl"
out vec4 v_front_color;
out vec4 v_back_color;
#else
out vec3 v_position;
#ifdef SHADING_FLAT
flat out vec3 v_normal;      // the face normal (the mesh is unindexed)
#else
out vec3 v_normal;
#endif
out vec4 v_color;
#endif
#if defined(GBUFFER) || defined(EXACT_SURFACE)
out vec3 v_object;           // object space: the probe's point, or the proxy's (exact.glsl)
#endif

void main() {
    vec4 world = model * vec4(in_position, 1.0);
    vec3 N = normal_matrix * in_normal;
#if COLOR_ATTRIBUTE
    vec4 color = in_color;
#else
    vec4 color = vec4(1.0);
#endif
#ifdef SHADING_GOURAUD
    v_front_color = lighting(world.xyz, N, true, color);
    v_back_color = TWO_SIDE_ON ? lighting(world.xyz, N, false, color) : v_front_color;
#else
    v_position = world.xyz;
#ifdef LAB_PREVIEW
    v_normal = normalize(N);  // the shader lab's reference while dragging: as slide 23's
#else
    v_normal = N;
#endif
    v_color = color;
#endif
#if defined(GBUFFER) || defined(EXACT_SURFACE)
    v_object = in_position;
#endif
    gl_Position = view_projection * world;
}
