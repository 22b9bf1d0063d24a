#version 450 core
// Pass (c), one TextureBlender iteration: folds up to HERD_BLEND_UNITS masks into one.
// Inputs come ordered unite-first: procedural masks unite (max), image masks then restrict
// (multiply). Input 0 of a later iteration is the previous iteration's result.
#ifndef HERD_BLEND_UNITS
#define HERD_BLEND_UNITS 16
#endif
uniform sampler2D u_inputs[HERD_BLEND_UNITS];
uniform int u_count;
uniform uint u_unite_bits;  // bit i set: input i unites (else it restricts)
uniform vec2 u_inverse_size;
uniform uint u_fetch_bits;  // bit i: input i is the target's size, read with texelFetch
layout(location = 0) out vec4 o_mask;
float herd_input(int i, vec2 uv, ivec2 texel) {
  return ((u_fetch_bits >> uint(i)) & 1u) != 0u ? texelFetch(u_inputs[i], texel, 0).r : texture(u_inputs[i], uv).r;
}

void main() {
  vec2 uv = gl_FragCoord.xy * u_inverse_size;
  ivec2 texel = ivec2(gl_FragCoord.xy);
  float acc = herd_input(0, uv, texel);
  for (int i = 1; i < u_count; ++i) {
    float v = herd_input(i, uv, texel);
    acc = ((u_unite_bits >> uint(i)) & 1u) != 0u ? max(acc, v) : acc * v;
  }
  o_mask = vec4(acc, 0.0, 0.0, 1.0);
}
