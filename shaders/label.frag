// label.frag: the label's text (its coverage in the texture's one channel) in one colour.

in vec2 v_uv;
out vec4 frag_color;

uniform sampler2D glyphs;
uniform vec4 color;

void main() {
    frag_color = vec4(color.rgb, color.a * texture(glyphs, v_uv).r);
}
