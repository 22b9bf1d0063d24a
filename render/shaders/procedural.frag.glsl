#version 450 core
// Pass (a): one procedural mask at the fragment's bind-pose position. Several masks of one
// modifier are drawn into the same target with GL_MAX blending: their union.
#include "noise.glsl"
in vec2 v_uv;
in vec3 v_position;
uniform vec3 u_frequency;
uniform vec3 u_displacement;
uniform float u_threshold;
uniform float u_sharpness;
uniform float u_distortion;
uniform vec3 u_bounds_min;
uniform vec3 u_bounds_max;
uniform float u_bounds_falloff;
layout(location = 0) out vec4 o_mask;
void main() {
  HerdProcedural m = HerdProcedural(u_frequency, u_displacement, u_threshold, u_sharpness, u_distortion,
                                    u_bounds_min, u_bounds_max, u_bounds_falloff);
  o_mask = vec4(herd_procedural_value(m, v_position), 0.0, 0.0, 1.0);
}
