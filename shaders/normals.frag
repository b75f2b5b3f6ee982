// normals.frag: a drawn normal's colour (alpha makes the right ones faint beside wrong ones).

in vec4 v_color;
out vec4 frag_color;

void main() {
    frag_color = v_color;
}
