// label.vert: a text label of the world view, a textured quad placed in the view's pixels
// (origin top-left), so that it keeps its size on screen and stays inside the view.

in vec2 in_pixel;
in vec2 in_uv;

uniform vec2 view_size;

out vec2 v_uv;

void main() {
    v_uv = in_uv;
    gl_Position = vec4(in_pixel.x / view_size.x * 2.0 - 1.0,
                       1.0 - in_pixel.y / view_size.y * 2.0, 0.0, 1.0);
}
