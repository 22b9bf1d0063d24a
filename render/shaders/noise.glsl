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

uint herd_lattice_hash(ivec3 c) {
  return herd_mix32(uint(c.x) * 0x8da6b343u + uint(c.y) * 0xd8163841u + uint(c.z) * 0xcb1ab31fu);
}

float herd_gradient_dot(uint h, vec3 d) {
  h &= 15u;
  float u = h < 8u ? d.x : d.y;
  float v = h < 4u ? d.y : ((h == 12u || h == 14u) ? d.x : d.z);
  return ((h & 1u) != 0u ? -u : u) + ((h & 2u) != 0u ? -v : v);
}

float herd_corner(ivec3 c, vec3 d) {
  precise float r = d.x * d.x + d.y * d.y + d.z * d.z;
  precise float t = max(0.5 - r, 0.0);
  t *= t;
  precise float k = t * t;
  return k * herd_gradient_dot(herd_lattice_hash(c), d);
}

float herd_snoise(vec3 p) {
  const float F3 = 1.0 / 3.0;
  const float G3 = 1.0 / 6.0;
  precise float s = (p.x + p.y + p.z) * F3;
  precise vec3 cell = floor(p + vec3(s));
  precise float t = (cell.x + cell.y + cell.z) * G3;
  precise vec3 d0 = p - (cell - vec3(t));
  // The third comparison is strict: ties still pick one valid simplex.
  vec3 g = vec3(d0.x >= d0.y ? 1.0 : 0.0, d0.y >= d0.z ? 1.0 : 0.0, d0.z > d0.x ? 1.0 : 0.0);
  vec3 l = vec3(1.0) - g;
  vec3 o1 = min(g, l.zxy);
  vec3 o2 = max(g, l.zxy);
  precise vec3 d1 = d0 - o1 + vec3(G3);
  precise vec3 d2 = d0 - o2 + vec3(2.0 * G3);
  precise vec3 d3 = d0 - vec3(1.0) + vec3(3.0 * G3);
  ivec3 c = ivec3(cell);
  precise float n = herd_corner(c, d0) + herd_corner(c + ivec3(o1), d1) +
                    herd_corner(c + ivec3(o2), d2) + herd_corner(c + ivec3(1), d3);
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
};

float herd_procedural_value(HerdProcedural m, vec3 p) {
  precise vec3 below = p - m.bounds_min;
  precise vec3 above = m.bounds_max - p;
  float depth = min(min(min(below.x, below.y), min(below.z, above.x)), min(above.y, above.z));
  if (depth <= 0.0) return 0.0;
  precise vec3 q = m.frequency * p + m.displacement;
#ifndef HERD_NO_DISTORTION  // defined for masks without distortion: a branch would still cost the noise
  if (m.distortion != 0.0) {
    precise vec3 qd = q * HERD_DISTORTION_FREQUENCY + HERD_DISTORTION_OFFSET;
    precise float w = herd_snoise(qd);
    q += vec3(m.distortion * w);
  }
#endif
  float n = herd_snoise(q);
  float inside = m.bounds_falloff > 0.0 ? smoothstep(0.0, m.bounds_falloff, depth) : 1.0;
  float top = max(m.threshold, 1.0);
  float threshold = m.threshold + (top - m.threshold) * (1.0 - inside);
  float kept = n >= threshold ? n : 0.0;
  return clamp(m.sharpness * kept, 0.0, 1.0);
}
