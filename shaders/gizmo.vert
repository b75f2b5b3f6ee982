// gizmo.vert: unlit world-view gizmos (eye axes, frustum, lights, labels): a position and a
// colour per vertex, already in world space.

in vec3 in_position;
in vec4 in_color;

uniform mat4 view_projection;

out vec4 v_color;

void main() {
    v_color = in_color;
    gl_Position = view_projection * vec4(in_position, 1.0);
}
