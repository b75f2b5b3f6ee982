// normals.vert: the drawn normals (pv112demo/gpu/normal_overlay.py). One line segment per
// instance, from a point of the surface (a vertex, or a triangle's centroid) along its normal:
// the point is mapped by the model matrix, the normal by the same normal matrix the lit
// surface uses (pv112demo.normals.model_normal_matrix: right or wrong, as the scene says),
// normalized, and scaled to normal_length world units. gl_VertexID 0 is the segment's start,
// 1 its end.

in vec3 in_origin;            // per instance, model space
in vec3 in_normal;            // per instance, model space

uniform mat4 model;           // object -> world
uniform mat3 normal_matrix;   // as the scene asks (inverse transpose, M's 3x3, or identity)
uniform mat4 view_projection;
uniform float normal_length;  // world units
uniform vec4 color;

out vec4 v_color;
out vec3 v_world;             // the end point in world space (tests read it back)

void main() {
    vec3 start = (model * vec4(in_origin, 1.0)).xyz;
    vec3 n = normal_matrix * in_normal;
    float len = length(n);
    vec3 dir = len > 0.0 ? n / len : vec3(0.0);
    v_world = gl_VertexID == 0 ? start : start + normal_length * dir;
    v_color = color;
    gl_Position = view_projection * vec4(v_world, 1.0);
}
