// 3D simplex noise and procedural masks: the GPU twin of herd/render/noise.hpp (same hash,
// gradients, skew/unskew constants and operation order; `precise` keeps the driver from fusing
// multiply-adds, so GPU and CPU round alike). Included before a stage's main().

const float HERD_SIMPLEX_SCALE = 76.0;
const float HERD_DISTORTION_FREQUENCY = 4.0;
const vec3 HERD_DISTORTION_OFFSET = vec3(19.1, 47.3, 73.7);

uint herd_mix32(uint x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

// The lattice corner c hashes to herd_mix32(c · K) (mod 2^32, K = HERD_LATTICE_KEYS). A
// simplex's corners are c0 + offsets in {0, 1}³, so they share c0 · K and add the offsets' keys:
// the same hashes (uint arithmetic wraps exactly) for 3 multiplies instead of 12.
const uvec3 HERD_LATTICE_KEYS = uvec3(0x8da6b343u, 0xd8163841u, 0xcb1ab31fu);

uint herd_lattice_hash(ivec3 c) {
  return herd_mix32(uint(c.x) * HERD_LATTICE_KEYS.x + uint(c.y) * HERD_LATTICE_KEYS.y +
                    uint(c.z) * HERD_LATTICE_KEYS.z);
}

uint herd_offset_key(bvec3 o) {
  return (o.x ? HERD_LATTICE_KEYS.x : 0u) + (o.y ? HERD_LATTICE_KEYS.y : 0u) +
         (o.z ? HERD_LATTICE_KEYS.z : 0u);
}

float herd_gradient_dot(uint h, vec3 d) {
  h &= 15u;
  float u = h < 8u ? d.x : d.y;
  float v = h < 4u ? d.y : ((h == 12u || h == 14u) ? d.x : d.z);
  return ((h & 1u) != 0u ? -u : u) + ((h & 2u) != 0u ? -v : v);
}

// One corner's contribution; `key` = the corner's c · K.
float herd_corner(uint key, vec3 d) {
  precise float r = d.x * d.x + d.y * d.y + d.z * d.z;
  precise float t = max(0.5 - r, 0.0);
  t *= t;
  precise float k = t * t;
  return k * herd_gradient_dot(herd_mix32(key), d);
}

float herd_snoise(vec3 p) {
  const float F3 = 1.0 / 3.0;
  const float G3 = 1.0 / 6.0;
  precise float s = (p.x + p.y + p.z) * F3;
  precise vec3 cell = floor(p + vec3(s));
  precise float t = (cell.x + cell.y + cell.z) * G3;
  precise vec3 d0 = p - (cell - vec3(t));
  // Rank the coordinates; the third comparison is strict: ties still pick one valid simplex.
  bvec3 g = bvec3(d0.x >= d0.y, d0.y >= d0.z, d0.z > d0.x);
  bvec3 l = not(g.zxy);
  bvec3 o1 = bvec3(g.x && l.x, g.y && l.y, g.z && l.z);  // min(g, 1 - g.zxy)
  bvec3 o2 = bvec3(g.x || l.x, g.y || l.y, g.z || l.z);  // max(g, 1 - g.zxy)
  precise vec3 d1 = d0 - vec3(o1) + vec3(G3);
  precise vec3 d2 = d0 - vec3(o2) + vec3(2.0 * G3);
  precise vec3 d3 = d0 - vec3(1.0) + vec3(3.0 * G3);
  ivec3 c = ivec3(cell);
  uint key = uint(c.x) * HERD_LATTICE_KEYS.x + uint(c.y) * HERD_LATTICE_KEYS.y +
             uint(c.z) * HERD_LATTICE_KEYS.z;
  precise float n = herd_corner(key, d0) + herd_corner(key + herd_offset_key(o1), d1) +
                    herd_corner(key + herd_offset_key(o2), d2) +
                    herd_corner(key + (HERD_LATTICE_KEYS.x + HERD_LATTICE_KEYS.y + HERD_LATTICE_KEYS.z), d3);
  return clamp(HERD_SIMPLEX_SCALE * n, -1.0, 1.0);
}

// One procedural texture's parameters (see herd::render::ProceduralTexture).
struct HerdProcedural {
  vec3 frequency;
  vec3 displacement;
  float threshold;
  float sharpness;
  float distortion;
  vec3 bounds_min;
  vec3 bounds_max;
  float bounds_falloff;
  float constant_noise;  // the noise of a mask with frequency 0 (HERD_CONSTANT_NOISE), from the CPU
};

// Without ifs or early returns: llvmpipe runs both sides of a branch under a lane mask anyway, and
// the mask bookkeeping costs more than selects.
float herd_procedural_value(HerdProcedural m, vec3 p) {
  precise vec3 below = p - m.bounds_min;
  precise vec3 above = m.bounds_max - p;
  float depth = min(min(min(below.x, below.y), min(below.z, above.x)), min(above.y, above.z));
#ifdef HERD_CONSTANT_NOISE
  // Frequency 0: the noise input is the same everywhere, so is the noise (computed once on the
  // CPU); only the bounds shape the mask.
  float n = m.constant_noise;
#else
  precise vec3 q = m.frequency * p + m.displacement;
#ifndef HERD_NO_DISTORTION  // defined for masks without distortion: a branch would still cost the noise
  precise vec3 qd = q * HERD_DISTORTION_FREQUENCY + HERD_DISTORTION_OFFSET;
  precise float w = herd_snoise(qd);
  q += vec3(m.distortion * w);
#endif
  float n = herd_snoise(q);
#endif
  float inside = m.bounds_falloff > 0.0 ? smoothstep(0.0, m.bounds_falloff, depth) : 1.0;
  float top = max(m.threshold, 1.0);
  float threshold = m.threshold + (top - m.threshold) * (1.0 - inside);
  float kept = n >= threshold ? n : 0.0;
  return depth > 0.0 ? clamp(m.sharpness * kept, 0.0, 1.0) : 0.0;
}
