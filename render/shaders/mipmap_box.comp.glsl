#version 450 core
// Pass (e): HERD_LEVELS (1 to 4) mip levels of an RGBA8 texture at once, each texel the mean of
// the 2 × 2 texels of the level above it (a box filter). Each invocation reads the
// 2^HERD_LEVELS-square block of the source level under one texel of the last level and writes
// every texel of the levels in between. The texture is seen through an r32ui view, one texel a
// uint: the four channels are summed two at a time in 16-bit lanes (a byte mask and a shift),
// so no texel is unpacked to floats. Each channel is the mean rounded half up, (sum + 2) / 4,
// whole 8-bit steps throughout: a level computed here equals the one computed from the stored
// level above it, however the levels are grouped into dispatches.
// Square power-of-two textures only (MipmapPass sends the others to glGenerateTextureMipmap).
#ifndef HERD_LEVELS
#define HERD_LEVELS 3  // MipmapPass builds 1 to 4
#endif
layout(local_size_x = 8, local_size_y = 8) in;
layout(r32ui, binding = 0) readonly uniform uimage2D u_source;
layout(r32ui, binding = 1) writeonly uniform uimage2D u_level_1;
#if HERD_LEVELS >= 2
layout(r32ui, binding = 2) writeonly uniform uimage2D u_level_2;
#endif
#if HERD_LEVELS >= 3
layout(r32ui, binding = 3) writeonly uniform uimage2D u_level_3;
#endif
#if HERD_LEVELS >= 4
layout(r32ui, binding = 4) writeonly uniform uimage2D u_level_4;
#endif

const uint low_bytes = 0x00ff00ffu;  // bytes 0 and 2 (red, blue); >> 8 gives green, alpha

uint mean4(uint a, uint b, uint c, uint d) {
  uint lo = (a & low_bytes) + (b & low_bytes) + (c & low_bytes) + (d & low_bytes) + 0x00020002u;
  uint hi = ((a >> 8) & low_bytes) + ((b >> 8) & low_bytes) + ((c >> 8) & low_bytes) + ((d >> 8) & low_bytes) +
            0x00020002u;
  return ((lo >> 2) & low_bytes) | (((hi >> 2) & low_bytes) << 8);
}

uint at(ivec2 p) { return imageLoad(u_source, p).x; }

// One texel of level n written at q, from the four texels below it that `finer` gives (the
// source for level 1, the level above otherwise): each level a function of its own, as GLSL
// has no recursion.
#define HERD_LEVEL(n, finer)                                                            \
  uint level_##n(ivec2 q) {                                                             \
    ivec2 b = 2 * q;                                                                    \
    uint m = mean4(finer(b), finer(b + ivec2(1, 0)), finer(b + ivec2(0, 1)),            \
                   finer(b + ivec2(1, 1)));                                             \
    imageStore(u_level_##n, q, uvec4(m));                                               \
    return m;                                                                           \
  }

HERD_LEVEL(1, at)
#if HERD_LEVELS >= 2
HERD_LEVEL(2, level_1)
#endif
#if HERD_LEVELS >= 3
HERD_LEVEL(3, level_2)
#endif
#if HERD_LEVELS >= 4
HERD_LEVEL(4, level_3)
#endif

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
#if HERD_LEVELS == 1
  if (any(greaterThanEqual(p, imageSize(u_level_1)))) return;
  level_1(p);
#elif HERD_LEVELS == 2
  if (any(greaterThanEqual(p, imageSize(u_level_2)))) return;
  level_2(p);
#elif HERD_LEVELS == 3
  if (any(greaterThanEqual(p, imageSize(u_level_3)))) return;
  level_3(p);
#else
  if (any(greaterThanEqual(p, imageSize(u_level_4)))) return;
  level_4(p);
#endif
}
