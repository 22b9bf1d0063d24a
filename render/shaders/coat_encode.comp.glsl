#version 450 core
// Block compression of one mip level of a finished coat (issue 18): each invocation encodes one
// 4 × 4 block of u_source's level u_level into a texel of u_blocks, whose bits glCopyImageSubData
// then moves into the compressed layer (the same block size: GL 4.3's compatible copies).
//   BC1 (GL_COMPRESSED_RGB_S3TC_DXT1_EXT; rg32ui): two RGB565 endpoints, 2-bit indices.
//   BC7 mode 6 (with HERD_BC7; GL_COMPRESSED_RGBA_BPTC_UNORM; rgba32ui): two RGBA endpoints of
//   7 bits and a p-bit each, 4-bit indices, one subset.
// Endpoints come from the block's principal axis (power iteration on its covariance), its
// extremes along it, then least-squares refits of the endpoints to the indices they give; the
// block with the least squared error is kept. Texels past a level's edge (levels under 4²)
// repeat the edge. The coat's alpha is its chart coverage, which nothing samples: both formats
// encode the colour only (BC7 with alpha 255).
layout(local_size_x = 8, local_size_y = 8) in;
uniform sampler2D u_source;  // unit 0
uniform int u_level;
uniform int u_first_row;  // the dispatch's first block row (a level encoded in slices)
#ifdef HERD_BC7
layout(rgba32ui, binding = 0) writeonly uniform uimage2D u_blocks;
const int palette_size = 16;
#else
layout(rg32ui, binding = 0) writeonly uniform uimage2D u_blocks;
const int palette_size = 4;
#endif

vec3 texels[16];

// The principal axis of the texels (unit length), from their mean.
vec3 principal_axis(vec3 mean) {
  float xx = 0.0, yy = 0.0, zz = 0.0, xy = 0.0, xz = 0.0, yz = 0.0;
  for (int i = 0; i < 16; ++i) {
    vec3 d = texels[i] - mean;
    xx += d.x * d.x;
    yy += d.y * d.y;
    zz += d.z * d.z;
    xy += d.x * d.y;
    xz += d.x * d.z;
    yz += d.y * d.z;
  }
  mat3 covariance = mat3(xx, xy, xz, xy, yy, yz, xz, yz, zz);
  vec3 axis = vec3(0.57735);
  for (int k = 0; k < 8; ++k) {
    vec3 next = covariance * axis;
    float len = length(next);
    if (len < 1e-6) break;
    axis = next / len;
  }
  return axis;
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
// Palette weight of endpoint 1 for each index (0: endpoint 0, 1: endpoint 1, then 1/3, 2/3).
float weight_of(int index) { return index == 0 ? 0.0 : index == 1 ? 1.0 : index == 2 ? 1.0 / 3.0 : 2.0 / 3.0; }
#else
const int weights4[16] = int[16](0, 4, 9, 13, 17, 21, 26, 30, 34, 38, 43, 47, 51, 55, 60, 64);
float weight_of(int index) { return float(weights4[index]) / 64.0; }
// An endpoint as 7 bits a channel and a p-bit (the p-bit of the two choices that errs least).
uvec4 to_7p(vec3 c) {
  float best = 1e30;
  uvec4 chosen = uvec4(0u);
  for (uint p = 0u; p < 2u; ++p) {
    vec3 q = clamp(round((c - float(p)) / 2.0), vec3(0.0), vec3(127.0));
    vec3 d = (q * 2.0 + float(p)) - c;
    float e = dot(d, d);
    if (e < best) {
      best = e;
      chosen = uvec4(uvec3(q), p);
    }
  }
  return chosen;
}
vec3 from_7p(uvec4 q) { return vec3(q.rgb * 2u + q.a); }
// Appends the low `count` bits of `value` at bit `at` (little-endian across the four words).
void put(inout uvec4 bits, inout int at, uint value, int count) {
  for (int b = 0; b < count; ++b) bits[(at + b) >> 5] |= ((value >> uint(b)) & 1u) << uint((at + b) & 31);
  at += count;
}
#endif

struct Block {
  uvec4 bits;
  float error;
  vec3 e0, e1;  // the decoded endpoints, for the next refit
};

// Encodes the texels between endpoints a and b (0..255 floats): quantized endpoints, each texel
// the nearest palette entry, the block's bits and its squared error.
Block encode(vec3 a, vec3 b) {
  Block block;
  vec3 c0, c1;
#ifndef HERD_BC7
  uint q0 = to_565(a), q1 = to_565(b);
  // Four-colour mode needs color0 > color1; equal endpoints are one colour (every index 0).
  bool swapped = q0 < q1;
  if (swapped) {
    uint t = q0;
    q0 = q1;
    q1 = t;
  }
  c0 = from_565(q0);
  c1 = from_565(q1);
#else
  uvec4 q0 = to_7p(a), q1 = to_7p(b);
  c0 = from_7p(q0);
  c1 = from_7p(q1);
#endif
  vec3 palette[palette_size];
  for (int k = 0; k < palette_size; ++k) {
#ifndef HERD_BC7
    palette[k] = mix(c0, c1, weight_of(k));
#else
    palette[k] = floor((c0 * float(64 - weights4[k]) + c1 * float(weights4[k]) + 32.0) / 64.0);
#endif
  }
  int indices[16];
  float error = 0.0;
  for (int i = 0; i < 16; ++i) {
    int best = 0;
    float best_d = 1e30;
    for (int k = 0; k < palette_size; ++k) {
      vec3 d = palette[k] - texels[i];
      float e = dot(d, d);
      if (e < best_d) {
        best_d = e;
        best = k;
      }
    }
#ifndef HERD_BC7
    if (q0 == q1) best = 0;
#endif
    indices[i] = best;
    error += best_d;
  }
  block.error = error;
  block.e0 = c0;
  block.e1 = c1;
#ifndef HERD_BC7
  uint index_bits = 0u;
  for (int i = 0; i < 16; ++i) index_bits |= uint(indices[i]) << (2 * i);
  block.bits = uvec4(q0 | (q1 << 16), index_bits, 0u, 0u);
#else
  // The anchor (texel 0) keeps its index's top bit implicit, 0: flip the endpoints if it is set.
  if (indices[0] >= 8) {
    uvec4 t = q0;
    q0 = q1;
    q1 = t;
    for (int i = 0; i < 16; ++i) indices[i] = 15 - indices[i];
    block.e0 = c1;
    block.e1 = c0;
  }
  uvec4 bits = uvec4(0u);
  int at = 0;
  put(bits, at, 1u << 6, 7);  // mode 6
  put(bits, at, q0.r, 7);
  put(bits, at, q1.r, 7);
  put(bits, at, q0.g, 7);
  put(bits, at, q1.g, 7);
  put(bits, at, q0.b, 7);
  put(bits, at, q1.b, 7);
  put(bits, at, 127u, 7);  // alpha: 254 or 255 with the endpoint's p-bit; nothing reads it
  put(bits, at, 127u, 7);
  put(bits, at, q0.a, 1);
  put(bits, at, q1.a, 1);
  put(bits, at, uint(indices[0]), 3);
  for (int i = 1; i < 16; ++i) put(bits, at, uint(indices[i]), 4);
  block.bits = bits;
#endif
  return block;
}

// The endpoints that fit the block's indices best (least squares of texel ≈ mix(a, b, w)).
bool refit(Block block, out vec3 a, out vec3 b) {
  // Recover each texel's weight from its nearest entry between the block's endpoints.
  float s00 = 0.0, s01 = 0.0, s11 = 0.0;
  vec3 r0 = vec3(0.0), r1 = vec3(0.0);
  for (int i = 0; i < 16; ++i) {
    int best = 0;
    float best_d = 1e30;
    for (int k = 0; k < palette_size; ++k) {
      vec3 d = mix(block.e0, block.e1, weight_of(k)) - texels[i];
      float e = dot(d, d);
      if (e < best_d) {
        best_d = e;
        best = k;
      }
    }
    float w = weight_of(best);
    s00 += (1.0 - w) * (1.0 - w);
    s01 += (1.0 - w) * w;
    s11 += w * w;
    r0 += (1.0 - w) * texels[i];
    r1 += w * texels[i];
  }
  float det = s00 * s11 - s01 * s01;
  if (abs(det) < 1e-6) return false;
  a = clamp((r0 * s11 - r1 * s01) / det, vec3(0.0), vec3(255.0));
  b = clamp((r1 * s00 - r0 * s01) / det, vec3(0.0), vec3(255.0));
  return true;
}

void main() {
  ivec2 block_at = ivec2(gl_GlobalInvocationID.xy) + ivec2(0, u_first_row);
  ivec2 blocks = imageSize(u_blocks);
  if (block_at.x >= blocks.x || block_at.y >= blocks.y) return;
  ivec2 size = textureSize(u_source, u_level);
  vec3 mean = vec3(0.0);
  for (int i = 0; i < 16; ++i) {
    ivec2 p = min(block_at * 4 + ivec2(i & 3, i >> 2), size - 1);
    texels[i] = texelFetch(u_source, p, u_level).rgb * 255.0;
    mean += texels[i];
  }
  mean /= 16.0;
  vec3 axis = principal_axis(mean);
  float lo = 1e30, hi = -1e30;
  for (int i = 0; i < 16; ++i) {
    float t = dot(texels[i] - mean, axis);
    lo = min(lo, t);
    hi = max(hi, t);
  }
  Block best = encode(clamp(mean + lo * axis, 0.0, 255.0), clamp(mean + hi * axis, 0.0, 255.0));
  Block current = best;
  for (int k = 0; k < 2 && best.error > 0.0; ++k) {
    vec3 a, b;
    if (!refit(current, a, b)) break;
    current = encode(a, b);
    if (current.error < best.error) best = current;
  }
#ifndef HERD_BC7
  imageStore(u_blocks, block_at, uvec4(best.bits.xy, 0u, 0u));
#else
  imageStore(u_blocks, block_at, best.bits);
#endif
}
