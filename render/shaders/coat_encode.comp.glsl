#version 450 core
// Block compression of one mip level of a finished coat (issue 18): each invocation encodes one
// 4 × 4 block of u_source's level u_level into a texel of u_blocks, whose bits glCopyImageSubData
// then moves into the compressed layer (the same block size: GL 4.3's compatible copies).
//   BC1 (GL_COMPRESSED_RGB_S3TC_DXT1_EXT; rg32ui): two RGB565 endpoints, 2-bit indices.
//   BC7 mode 6 (with HERD_BC7; GL_COMPRESSED_RGBA_BPTC_UNORM; rgba32ui): two RGBA endpoints of
//   7 bits and a p-bit each, 4-bit indices, one subset.
// Endpoints come from the block's principal axis (a power-iteration step on its covariance) and
// its extremes along it; one least-squares refit of the endpoints to the indices they give
// follows, and the better of the two encodings is kept.
// The encoder is written for speed on a software rasterizer (llvmpipe runs one invocation a SIMD
// lane, and any data-dependent array index or inner loop costs it dearly): every loop runs a
// constant 16 times over texels read once into registers; a texel's index is its projection onto
// the quantized endpoints' segment, rounded (their palette is spread evenly along that segment,
// so the nearest step of the projection is the nearest entry: no search over the palette); and
// the refit's sums and the squared error come from a few sums gathered while indexing. What
// remains is mostly the 16 texel fetches themselves.
// Texels past a level's edge (levels under 4²) repeat the edge. The coat's alpha is its chart
// coverage, which nothing samples: both formats encode the colour only (BC7 with alpha 255).
layout(local_size_x = 8, local_size_y = 8) in;  // coat_encoder.cpp's group_size
uniform sampler2D u_source;                     // unit 0
uniform int u_level;
uniform int u_first_row;  // the dispatch's first block row (a level encoded in slices)
#ifdef HERD_BC7
layout(rgba32ui, binding = 0) writeonly uniform uimage2D u_blocks;
const float index_steps = 15.0;  // 4-bit indices
#else
layout(rg32ui, binding = 0) writeonly uniform uimage2D u_blocks;
const float index_steps = 3.0;  // 2-bit indices
#endif

// The block's texels (0..255), read once; only ever indexed by the unrolled loops' constants.
vec3 texels[16];
vec3 texel_mean;
float texel_spread;  // Σ |texel - mean|²: with the mean, any encoding's squared error follows

// The principal axis of the texels (unit length), about their mean; sets texel_spread.
vec3 principal_axis() {
  float xx = 0.0, yy = 0.0, zz = 0.0, xy = 0.0, xz = 0.0, yz = 0.0;
  for (int i = 0; i < 16; ++i) {
    vec3 d = texels[i] - texel_mean;
    xx += d.x * d.x;
    yy += d.y * d.y;
    zz += d.z * d.z;
    xy += d.x * d.y;
    xz += d.x * d.z;
    yz += d.y * d.z;
  }
  texel_spread = xx + yy + zz;
  mat3 covariance = mat3(xx, xy, xz, xy, yy, yz, xz, yz, zz);
  // Power iteration from the covariance's column of the widest channel (the covariance applied
  // to that channel's unit vector, never orthogonal to the principal axis): one more step is
  // close enough, since the refit corrects the endpoints after. Normalized without a branch: a
  // flat block's axis stays zero, its extremes the mean.
  vec3 axis = xx >= yy && xx >= zz ? covariance[0] : yy >= zz ? covariance[1] : covariance[2];
  axis = covariance * axis;
  return axis * inversesqrt(max(dot(axis, axis), 1e-30));
}

#ifndef HERD_BC7
// RGB565 of an endpoint (0..255 floats), rounded, and the colour a decoder expands it to.
uint to_565(vec3 c) {
  uvec3 q = uvec3(clamp(round(c * vec3(31.0, 63.0, 31.0) / 255.0), vec3(0.0), vec3(31.0, 63.0, 31.0)));
  return (q.r << 11) | (q.g << 5) | q.b;
}
vec3 from_565(uint v) {
  uvec3 q = uvec3(v >> 11, (v >> 5) & 63u, v & 31u);
  return vec3((q.r << 3) | (q.r >> 2), (q.g << 2) | (q.g >> 4), (q.b << 3) | (q.b >> 2));
}
#else
// An endpoint as 7 bits a channel and a p-bit (the p-bit of the two choices that errs least).
uvec4 to_7p(vec3 c) {
  vec3 q0 = clamp(round(c / 2.0), vec3(0.0), vec3(127.0));
  vec3 q1 = clamp(round((c - 1.0) / 2.0), vec3(0.0), vec3(127.0));
  vec3 d0 = q0 * 2.0 - c, d1 = q1 * 2.0 + 1.0 - c;
  return dot(d1, d1) < dot(d0, d0) ? uvec4(uvec3(q1), 1u) : uvec4(uvec3(q0), 0u);
}
vec3 from_7p(uvec4 q) { return vec3(q.rgb * 2u + q.a); }
#endif

struct Encoding {
  uvec4 bits;
  float error;  // squared, over the block's texels
  bool refits;  // whether a, b hold a refit (false where every texel took the same index)
  vec3 a, b;    // the endpoints that fit this encoding's indices best, for the next try
};

// Encodes the texels between endpoints a and b (0..255 floats): the quantized endpoints, each
// texel's index, the block's bits and squared error, and the least-squares refit of a and b to
// those indices (texel ≈ mix(a, b, w) at each texel's weight w).
Encoding encode(vec3 a, vec3 b) {
#ifndef HERD_BC7
  uint qa = to_565(a), qb = to_565(b);
  vec3 ca = from_565(qa), cb = from_565(qb);
#else
  uvec4 qa = to_7p(a), qb = to_7p(b);
  vec3 ca = from_7p(qa), cb = from_7p(qb);
#endif
  // A texel's position along the segment ca → cb, in index steps (0 at ca, index_steps at cb).
  vec3 span = cb - ca;
  float span_sq = dot(span, span);
  vec3 to_step = span_sq > 0.0 ? span * (index_steps / span_sq) : vec3(0.0);
  float step_at_ca = dot(ca, to_step);
  // Per texel only the sums below: the refit's normal equations and the error come from them.
  float sum_w = 0.0, sum_ww = 0.0, sum_wt = 0.0;  // weights w, and w · t (t: the unrounded step)
  vec3 sum_wx = vec3(0.0);
#ifndef HERD_BC7
  uint steps = 0u;  // each texel's step, 2 bits apiece (texel i at bit 2i)
#else
  uvec2 steps = uvec2(0u);  // each texel's step, 4 bits apiece, texels 0..7 then 8..15
#endif
  for (int i = 0; i < 16; ++i) {
    float t = dot(texels[i], to_step) - step_at_ca;
    float step = clamp(round(t), 0.0, index_steps);
#ifndef HERD_BC7
    float w = step / 3.0;
#else
    float w = floor(step * (64.0 / 15.0) + 0.5) / 64.0;  // BC7's 4-bit weights: round(64 · step / 15)
#endif
    sum_w += w;
    sum_ww += w * w;
    sum_wt += w * t;
    sum_wx += w * texels[i];
#ifndef HERD_BC7
    steps |= uint(step) << (2 * i);
#else
    steps[i >> 3] |= uint(step) << (4 * (i & 7));
#endif
  }
  Encoding encoding;
  // Σ |x - mix(ca, cb, w)|² = Σ |x - ca|² - 2 Σ w (x - ca)·span + Σ w² |span|², where
  // (x - ca)·span is (t / index_steps) |span|² and Σ |x - ca|² = spread + 16 |mean - ca|².
  // (BC7's decoder rounds each blend, which this leaves out: it only ranks the tries.)
  vec3 off = texel_mean - ca;
  encoding.error = texel_spread + 16.0 * dot(off, off) + span_sq * (sum_ww - 2.0 * sum_wt / index_steps);
  // Least squares of texel ≈ (1 - w) a + w b: [s00 s01; s01 s11] [a; b] = [r0; r1].
  float s00 = 16.0 - 2.0 * sum_w + sum_ww, s01 = sum_w - sum_ww, s11 = sum_ww;
  vec3 r0 = 16.0 * texel_mean - sum_wx, r1 = sum_wx;
  float det = s00 * s11 - s01 * s01;
  encoding.refits = det > 1e-6;
  encoding.a = clamp((r0 * s11 - r1 * s01) / det, vec3(0.0), vec3(255.0));
  encoding.b = clamp((r1 * s00 - r0 * s01) / det, vec3(0.0), vec3(255.0));
#ifndef HERD_BC7
  // Four-colour mode needs color0 > color1: where qa < qb, b becomes color0 and every step
  // counts from the other end (3 - step: both bits flipped). Equal endpoints are one colour,
  // span 0, every step 0 (index 3 would be black in the three-colour mode they select).
  if (qa < qb) steps = ~steps;
  // BC1's index of each step (bits h l) from color0: 0 → 0 (color0), 1 → 2 (⅔ color0 + ⅓
  // color1), 2 → 3 (⅓ color0 + ⅔ color1), 3 → 1 (color1): the index's bits are (h ^ l) h.
  uint high = (steps >> 1) & 0x55555555u, low = steps & 0x55555555u;
  uint index_bits = ((high ^ low) << 1) | high;
  encoding.bits = uvec4(max(qa, qb) | (min(qa, qb) << 16), index_bits, 0u, 0u);
#else
  // The anchor (texel 0) keeps its index's top bit implicit, 0: where it is set, swap the
  // endpoints and count every index from the other end (15 - index: all four bits flipped).
  if ((steps.x & 8u) != 0u) {
    uvec4 t = qa;
    qa = qb;
    qb = t;
    steps = ~steps;
  }
  // Mode 6's layout, from bit 0: mode (7 bits, 1 << 6), R0 R1 G0 G1 B0 B1 A0 A1 (7 bits each),
  // P0 P1, the anchor's index (3 bits), then 15 indices of 4 bits: the last 60 bits are the
  // steps as packed above, less the anchor's top bit.
  const uint alpha = 127u;  // 254 or 255 with the endpoint's p-bit; nothing reads it
  encoding.bits.x = (1u << 6) | (qa.r << 7) | (qb.r << 14) | (qa.g << 21) | (qb.g << 28);
  encoding.bits.y = (qb.g >> 4) | (qa.b << 3) | (qb.b << 10) | (alpha << 17) | (alpha << 24) | (qa.a << 31);
  encoding.bits.z = qb.a | ((steps.x & 7u) << 1) | (steps.x & ~15u);
  encoding.bits.w = steps.y;
#endif
  return encoding;
}

void main() {
  ivec2 block_at = ivec2(gl_GlobalInvocationID.xy) + ivec2(0, u_first_row);
  ivec2 blocks = imageSize(u_blocks);
  if (block_at.x >= blocks.x || block_at.y >= blocks.y) return;
  ivec2 last = textureSize(u_source, u_level) - 1;
  vec3 sum = vec3(0.0);
  for (int i = 0; i < 16; ++i) {
    texels[i] = texelFetch(u_source, min(block_at * 4 + ivec2(i & 3, i >> 2), last), u_level).rgb * 255.0;
    sum += texels[i];
  }
  texel_mean = sum / 16.0;
  vec3 axis = principal_axis();
  float lo = 1e30, hi = -1e30;
  for (int i = 0; i < 16; ++i) {
    float t = dot(texels[i] - texel_mean, axis);
    lo = min(lo, t);
    hi = max(hi, t);
  }
  Encoding best = encode(clamp(texel_mean + lo * axis, 0.0, 255.0), clamp(texel_mean + hi * axis, 0.0, 255.0));
  // (An error under 1 is as good as exact, give or take the float sums it comes from.)
  if (best.refits && best.error >= 1.0) {
    Encoding refit = encode(best.a, best.b);
    if (refit.error < best.error) best = refit;
  }
#ifndef HERD_BC7
  imageStore(u_blocks, block_at, uvec4(best.bits.xy, 0u, 0u));
#else
  imageStore(u_blocks, block_at, best.bits);
#endif
}
