#version 450 core
// Pass (a) from a position map: the procedural mask at each covered texel's bind-pose position,
// drawn full-screen under a scissor box around the charts inside the mask's bounds.
#include "noise.glsl"
uniform sampler2D u_positions;  // xyz = position, a = coverage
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
  vec4 texel = texelFetch(u_positions, ivec2(gl_FragCoord.xy), 0);
  float value = 0.0;
  if (texel.a >= 0.5) {
    HerdProcedural m = HerdProcedural(u_frequency, u_displacement, u_threshold, u_sharpness, u_distortion,
                                      u_bounds_min, u_bounds_max, u_bounds_falloff);
    value = herd_procedural_value(m, texel.xyz);
  }
  o_mask = vec4(value, 0.0, 0.0, 1.0);
}
