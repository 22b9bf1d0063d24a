#version 450 core
// Pass (a) from a position map: the procedural mask at each covered texel's bind-pose position,
// drawn full-screen under a scissor box around the charts inside the mask's bounds.
#include "noise.glsl"
#include "procedural_uniforms.glsl"
uniform sampler2D u_positions;  // xyz = position, a = coverage
layout(location = 0) out vec4 o_mask;
void main() {
  vec4 texel = texelFetch(u_positions, ivec2(gl_FragCoord.xy), 0);
  float value = 0.0;
  if (texel.a >= 0.5) {
    HerdProcedural m = herd_procedural_from_uniforms();
    value = herd_procedural_value(m, texel.xyz);
  }
  o_mask = vec4(value);  // every channel: a colour mask picks the one a shared target gives it
}
