#version 450 core
// Pass (a) from a position map: the procedural mask at each covered texel's bind-pose position,
// drawn full-screen under a scissor box, or over the tiles, around the charts inside the mask's
// bounds. Uncovered texels give 0 (by a select: the noise costs the same under a branch).
// With HERD_RESTRICTS n, the mask rounded to 8 bits is multiplied by n image masks (red: fetched
// when they all have the target's size, HERD_RESTRICT_FETCH, else sampled at the texel's
// centre): a modifier's whole mask, (union) × (image masks), made here over the union's tiles
// instead of by the filter over every texel. max(a·r, b·r) = max(a, b)·r, so each
// mask of the union may multiply on its own before the GL_MAX blend.
#include "noise.glsl"
#include "procedural_parameters.glsl"
uniform sampler2D u_positions;  // xyz = position, a = coverage
layout(location = 0) out vec4 o_mask;
#ifdef HERD_RESTRICTS
#include "rounding.glsl"
uniform sampler2D u_restrict[HERD_RESTRICTS];  // units 1, 2, ...
#endif
void main() {
  vec4 texel = texelFetch(u_positions, ivec2(gl_FragCoord.xy), 0);
  HerdProcedural m = herd_procedural_parameters();
  float value = herd_procedural_value(m, texel.xyz);
  value = texel.a >= 0.5 ? value : 0.0;
#ifdef HERD_RESTRICTS
  value = herd_r8(value);
#ifdef HERD_RESTRICT_FETCH
  // Every image mask has the target's size: its texel, as the filter would fetch it.
  for (int k = 0; k < HERD_RESTRICTS; ++k) value *= texelFetch(u_restrict[k], ivec2(gl_FragCoord.xy), 0).r;
#else
  vec2 uv = gl_FragCoord.xy / vec2(textureSize(u_positions, 0));
  for (int k = 0; k < HERD_RESTRICTS; ++k) value *= texture(u_restrict[k], uv).r;
#endif
#endif
  o_mask = vec4(value);  // every channel: a colour mask picks the one a shared target gives it
}
