#version 450 core
// The masks of modifiers that have image masks only, made ahead for a packed filter chain
// (ColourFilterPass::apply): channel c is the product of the image masks (red, sampled at
// the texel's centre) whose u_use[k] has component c at 1. A select by 1.0 or 0.0 is exact, so
// a channel of one mask is that mask's texel. A colour mask keeps the channels no mask uses.
#ifndef HERD_IMAGES
#define HERD_IMAGES 4  // TextureBlender::max_products
#endif
uniform sampler2D u_images[HERD_IMAGES];  // units 0, 1, ...
uniform vec4 u_use[HERD_IMAGES];
uniform vec2 u_inverse_size;  // of the target
layout(location = 0) out vec4 o_mask;
void main() {
  vec2 uv = gl_FragCoord.xy * u_inverse_size;
  vec4 product = vec4(1.0);
#ifdef HERD_FETCH
  // Every mask has the target's size: read its texel (the same value, for less).
  for (int k = 0; k < HERD_IMAGES; ++k) {
    product *= mix(vec4(1.0), vec4(texelFetch(u_images[k], ivec2(gl_FragCoord.xy), 0).r), u_use[k]);
  }
#else
  for (int k = 0; k < HERD_IMAGES; ++k) product *= mix(vec4(1.0), vec4(texture(u_images[k], uv).r), u_use[k]);
#endif
  o_mask = product;
}
