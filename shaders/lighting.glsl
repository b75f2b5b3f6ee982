// lighting.glsl: the fixed-function lighting equation of OpenGL 2.1 (spec 2.14.1), term by
// term as pv112demo/shading.py computes it: the same names, the same order of operations.
// Included by surface.vert (gouraud: per vertex) and surface.frag (phong, flat, toon: per
// fragment). Everything is in world space; lights arrive there from the CPU (eye-space lights
// already mapped through the inverse view matrix, positions never divided by w).
//
// Functions, in the order of shading.py: safe_normalize, pow_gl, attenuation_factor,
// spot_factor, specular_factor, light_term, lighting, toon. Which terms of the equation are
// drawn ([shading] terms) is compiled in: GLOBAL_AMBIENT_ON, AMBIENT_ON, DIFFUSE_ON, and
// EMISSION_ON / SPECULAR_ON(i), which also say whether the material has any.
// shading.py calls each line of light_term and lighting that computes a vector or a term
// (L, the ambient, diffuse and specular terms, R, H, the attenuation and spot factors, N,
// emission, global ambient, the clamp) through its Equation, so that the shader lab's
// mistakes can replace one; here they are written out inline, the same expressions.
// What each light and material is made of at compile time (NUM_LIGHTS, POSITIONAL(i), ...)
// comes from features.glsl.

#include "features.glsl"

const float ATTENUATION_MIN_DENOMINATOR = 1e-30;  // shading.ATTENUATION_MIN_DENOMINATOR

struct Light {
    vec4 position;        // world space, homogeneous (w kept, rescaled so max |component| = 1)
    vec3 ambient;         // Ia
    vec3 diffuse;         // Id
    vec3 specular;        // Is
    vec3 spot_direction;  // unit world-space axis (zero if the scene's is zero)
    float spot_exponent;
    float spot_cos_cutoff;
    vec3 attenuation;     // Kc, Kl, Kq
};

struct Material {
    vec4 ambient;         // Ka
    vec4 diffuse;         // Kd (its alpha is the result's alpha)
    vec3 specular;        // Ks
    vec3 emission;        // Ke
    float shininess;      // Se
};

#if NUM_LIGHTS > 0
uniform Light lights[NUM_LIGHTS];
#endif
uniform Material front_material;
uniform Material back_material;
uniform vec3 global_ambient;    // GL_LIGHT_MODEL_AMBIENT
uniform vec3 eye_position;      // the scene camera's eye (world)
uniform vec3 viewer_direction;  // towards the infinite viewer (world)

// Unit vector, zero stays zero; scaled by the largest component first like shading.normalize.
vec3 safe_normalize(vec3 v) {
    float m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    if (m == 0.0) return vec3(0.0);
    vec3 u = v / m;
    return u * inversesqrt(dot(u, u));
}

// x^s for x >= 0 with pow(0, 0) = 1 (spec 2.1.1); GLSL's pow is undefined at x = 0.
// (Not "gl_pow": GLSL reserves the gl_ prefix.)
float pow_gl(float x, float s) {
#ifdef LAB_PREVIEW
    return pow(x, s);  // the shader lab's preview: pow(0, 0) as the driver has it (the lab allows both)
#else
    return x > 0.0 ? pow(x, s) : (s == 0.0 ? 1.0 : 0.0);
#endif
}

// 1 / (Kc + Kl d + Kq d^2); without Kl and Kq the constant 1 / Kc (d unused: no 0 * inf).
float attenuation_factor(vec3 k, float d, bool attenuated) {
    if (!attenuated) return 1.0 / max(k.x, ATTENUATION_MIN_DENOMINATOR);
    float inner = k.y + (k.z > 0.0 ? k.z * d : 0.0);  // Horner; no 0 * inf
    float den = k.x + d * inner;
    return 1.0 / max(den, ATTENUATION_MIN_DENOMINATOR);
}

// max(spot_cos, 0)^exponent inside the cone (spot_cos >= cos(cutoff)), 0 outside.
float spot_factor(float spot_cos, float cos_cutoff, float exponent) {
    return spot_cos >= cos_cutoff ? pow_gl(max(spot_cos, 0.0), exponent) : 0.0;
}

// f * max(spec_dot, 0)^Se: f = 0 where the light is behind the surface (n.L <= 0).
float specular_factor(float n_dot_l, float spec_dot, float Se) {
    float f = n_dot_l > 0.0 ? 1.0 : 0.0;
    return f * pow_gl(max(spec_dot, 0.0), Se);
}

// One light's attenuation * spot * (ambient + diffuse + specular).
vec3 light_term(int i, vec3 V, vec3 N, vec3 E, vec3 Ka, vec3 Kd, vec3 Ks, float Se) {
#if NUM_LIGHTS > 0
    vec4 P = lights[i].position;
    // L: towards the light. w-scaled (P.xyz - w V) instead of P.xyz / w - V: never divides
    // by w, and w = 0 gives the directional light's direction.
    vec3 L_vec = P.xyz - P.w * V;
    vec3 L = safe_normalize(L_vec);
    float n_dot_l = dot(N, L);

    // ambient: Ka * Ia, no direction at all
    vec3 ambient = AMBIENT_ON ? Ka * lights[i].ambient : vec3(0.0);
    // diffuse: Lambert's cosine law, max(n.L, 0) * Kd * Id
    vec3 diffuse = DIFFUSE_ON ? max(n_dot_l, 0.0) * Kd * lights[i].diffuse : vec3(0.0);
    // specular: f * max(n.H, 0)^Se * Ks * Is, f = 0 where the light is behind (n.L <= 0)
    vec3 specular = vec3(0.0);
    if (SPECULAR_ON(i)) {
        float spec_dot;
        if (SPECULAR_PHONG_ON) {
            vec3 R = 2.0 * n_dot_l * N - L;  // L mirrored about N
            spec_dot = dot(R, E);
        } else {
            vec3 H = safe_normalize(L + E);  // half vector
            spec_dot = dot(N, H);
        }
        specular = specular_factor(n_dot_l, spec_dot, Se) * Ks * lights[i].specular;
    }

    // attenuation: 1 / (Kc + Kl d + Kq d^2), positional lights only
    float attenuation = 1.0;
    if (POSITIONAL(i)) {
        // d = |P.xyz - w V| / w may be inf (tiny w): then attenuation is 0, its limit.
        float d = ATTENUATED(i) ? length(L_vec) / P.w : 0.0;
        attenuation = attenuation_factor(lights[i].attenuation, d, ATTENUATED(i));
    }

    // spot: max(-L . S, 0)^exponent inside the cone, 0 outside, 1 for cutoff 180
    float spot = 1.0;
    if (SPOT(i)) {
        float spot_cos = -dot(L, lights[i].spot_direction);
        spot = spot_factor(spot_cos, lights[i].spot_cos_cutoff, lights[i].spot_exponent);
    }

    return attenuation * spot * (ambient + diffuse + specular);
#else
    return vec3(0.0);
#endif
}

// The lit colour of a surface point V with normal N_in (any length), as shading.shade.
vec4 lighting(vec3 V, vec3 N_in, bool front_facing, vec4 vertex_color) {
    bool front = TWO_SIDE_ON ? front_facing : true;
    // Two-sided lighting lights a back face as seen from behind: the normal turns around.
    vec3 N = safe_normalize(N_in);
    N = front ? N : -N;
    vec4 Ka = front ? front_material.ambient : back_material.ambient;
    vec4 Kd = front ? front_material.diffuse : back_material.diffuse;
    vec3 Ks = front ? front_material.specular : back_material.specular;
    vec3 Ke = front ? front_material.emission : back_material.emission;
    float Se = front ? front_material.shininess : back_material.shininess;
    if (COLOR_MATERIAL_ON) {
        Ka = vertex_color;
        Kd = vertex_color;
    }
    // E: direction to the viewer; the infinite viewer looks along eye space's -z everywhere.
    vec3 E = LOCAL_VIEWER_ON ? safe_normalize(eye_position - V) : viewer_direction;

    // emission: light the surface gives off itself
    vec3 emission = EMISSION_ON ? Ke : vec3(0.0);
    // global ambient: the light model's ambient, reflected by Ka
    vec3 global = GLOBAL_AMBIENT_ON ? global_ambient * Ka.rgb : vec3(0.0);

    vec3 total = emission + global;
    for (int i = 0; i < LIGHT_COUNT; ++i) {
        total += light_term(i, V, N, E, Ka.rgb, Kd.rgb, Ks, Se);
    }
    return vec4(clamp(total, 0.0, 1.0), clamp(Kd.a, 0.0, 1.0));
}

// The lecture's toon shading: n.L of the first light picks one of four colours.
uniform vec3 toon_thresholds;
uniform vec3 toon_colors[4];

vec4 toon(vec3 V, vec3 N_in, bool front_facing, vec4 vertex_color) {
    bool front = TWO_SIDE_ON ? front_facing : true;
    vec3 N = safe_normalize(N_in);
    N = front ? N : -N;
    vec4 Kd = COLOR_MATERIAL_ON ? vertex_color
        : (front ? front_material.diffuse : back_material.diffuse);
    float intensity = 0.0;
#if NUM_LIGHTS > 0
    if (LIGHT_COUNT > 0) {
        vec4 P = lights[0].position;
        intensity = dot(N, safe_normalize(P.xyz - P.w * V));
    }
#endif
    vec3 rgb = intensity > toon_thresholds.x ? toon_colors[0]
        : intensity > toon_thresholds.y ? toon_colors[1]
        : intensity > toon_thresholds.z ? toon_colors[2] : toon_colors[3];
    return vec4(rgb, clamp(Kd.a, 0.0, 1.0));
}
