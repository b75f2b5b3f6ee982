// features.glsl: what the scene needs compiled in, as the names lighting.glsl reads.
// Included by lighting.glsl (first), so that lighting.glsl itself opens on the equation.
//
// Specialization: pv112demo/gpu/programs.py chooses these #defines from the scene:
//   NUM_LIGHTS n                       enabled lights, in scene order
//   LIGHT_POSITIONAL bool[](b0, ...)   false: directional (w = 0), true: positional
//   LIGHT_SPOT bool[](b0, ...)         a cone (cutoff != 180; directional lights too)
//   LIGHT_ATTENUATED bool[](b0, ...)   distance attenuation (positional, Kl or Kq > 0)
//   LIGHT_SPECULAR bool[](b0, ...)     specular term (light and material specular not black,
//                                      and "specular" in [shading] terms)
//   TWO_SIDE, LOCAL_VIEWER, EMISSION, SPECULAR_PHONG, COLOR_MATERIAL: true or false
//   GLOBAL_AMBIENT, AMBIENT, DIFFUSE false: a term [shading] terms leaves out (defined only
//   then; true by default). EMISSION is false when "emission" is left out, LIGHT_SPECULAR
//   when "specular" is.
// With GENERAL defined instead, all of these are uniforms: one program for every scene.

#define MAX_LIGHTS 8

#ifdef GENERAL
#define NUM_LIGHTS MAX_LIGHTS
uniform int light_count;
uniform bool light_positional[MAX_LIGHTS];
uniform bool light_spot[MAX_LIGHTS];
uniform bool light_attenuated[MAX_LIGHTS];
uniform bool light_specular[MAX_LIGHTS];
uniform bool two_side;
uniform bool local_viewer;
uniform bool emission_on;
uniform bool specular_phong;
uniform bool color_material;
uniform bool global_ambient_on;
uniform bool ambient_on;
uniform bool diffuse_on;
#define LIGHT_COUNT light_count
#define POSITIONAL(i) light_positional[i]
#define SPOT(i) light_spot[i]
#define ATTENUATED(i) light_attenuated[i]
#define SPECULAR_ON(i) light_specular[i]
#define TWO_SIDE_ON two_side
#define LOCAL_VIEWER_ON local_viewer
#define EMISSION_ON emission_on
#define SPECULAR_PHONG_ON specular_phong
#define COLOR_MATERIAL_ON color_material
#define GLOBAL_AMBIENT_ON global_ambient_on
#define AMBIENT_ON ambient_on
#define DIFFUSE_ON diffuse_on
#else
#if NUM_LIGHTS > 0
const bool light_positional[NUM_LIGHTS] = LIGHT_POSITIONAL;
const bool light_spot[NUM_LIGHTS] = LIGHT_SPOT;
const bool light_attenuated[NUM_LIGHTS] = LIGHT_ATTENUATED;
const bool light_specular[NUM_LIGHTS] = LIGHT_SPECULAR;
#endif
#define LIGHT_COUNT NUM_LIGHTS
#define POSITIONAL(i) light_positional[i]
#define SPOT(i) light_spot[i]
#define ATTENUATED(i) light_attenuated[i]
#define SPECULAR_ON(i) light_specular[i]
#define TWO_SIDE_ON TWO_SIDE
#define LOCAL_VIEWER_ON LOCAL_VIEWER
#define EMISSION_ON EMISSION
#define SPECULAR_PHONG_ON SPECULAR_PHONG
#define COLOR_MATERIAL_ON COLOR_MATERIAL
#ifndef GLOBAL_AMBIENT
#define GLOBAL_AMBIENT true
#endif
#ifndef AMBIENT
#define AMBIENT true
#endif
#ifndef DIFFUSE
#define DIFFUSE true
#endif
#define GLOBAL_AMBIENT_ON GLOBAL_AMBIENT
#define AMBIENT_ON AMBIENT
#define DIFFUSE_ON DIFFUSE
#endif
