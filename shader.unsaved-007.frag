// exercise: 01-difuzni
#version 330 core
in vec3 N;
in vec3 v;
out vec4 final_color;

uniform vec3 material_diffuse_color;
uniform vec4 light_position;
uniform vec3 light_diffuse_color;

void main()
{
    vec3 L = normalize(light_position.xyz); // Toto platí pro směrové světlo, tedy za
                                            // předpokladu, že light_position je místo
                                            // v nekonečnu, ODKUD světlo svítí
    vec3 normN = normalize(N);
    vec3 Idiff = light_diffuse_color * material_diffuse_color
                 * max(dot(normN, L), 0.0);
    Idiff = clamp(Idiff, 0.0, 1.0);
    final_color = vec4(Idiff, 1.0);
}
// typed
