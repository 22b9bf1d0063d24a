#version 450 core
// Pass (a) from a position map: the procedural mask at each covered texel's bind-pose position,
// drawn full-screen under a scissor box, or over the tiles, around the charts inside the mask's
// bounds. Uncovered texels give 0 (by a select: the noise costs the same under a branch).
#include "noise.glsl"
#include "procedural_uniforms.glsl"
uniform sampler2D u_positions;  // xyz = position, a = coverage
layout(location = 0) out vec4 o_mask;
void main() {
  vec4 texel = texelFetch(u_positions, ivec2(gl_FragCoord.xy), 0);
  HerdProcedural m = herd_procedural_from_uniforms();
  float value = herd_procedural_value(m, texel.xyz);
  value = texel.a >= 0.5 ? value : 0.0;
  o_mask = vec4(value);  // every channel: a colour mask picks the one a shared target gives it
}
