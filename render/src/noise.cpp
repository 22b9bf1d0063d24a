#include "herd/render/noise.hpp"

#include <algorithm>
#include <cmath>

namespace herd::render {
namespace {

// Bit mixer (a 32-bit avalanche: xor-shift, multiply, xor-shift, multiply, xor-shift).
std::uint32_t mix32(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

// One of the 12 cube-edge gradients (4 of 16 codes repeat) dotted with d, branch-free in GLSL.
float gradient_dot(std::uint32_t h, glm::vec3 d) {
  h &= 15u;
  const float u = h < 8u ? d.x : d.y;
  const float v = h < 4u ? d.y : ((h == 12u || h == 14u) ? d.x : d.z);
  return ((h & 1u) != 0u ? -u : u) + ((h & 2u) != 0u ? -v : v);
}

// The lattice corner c hashes to mix32(c · K) (mod 2^32); a simplex's corners c0 + o, o in
// {0, 1}³, share c0 · K and add o · K: the same hashes (unsigned arithmetic wraps exactly) for
// fewer multiplies, as noise.glsl computes them.
constexpr std::uint32_t key_x = 0x8da6b343u;
constexpr std::uint32_t key_y = 0xd8163841u;
constexpr std::uint32_t key_z = 0xcb1ab31fu;

std::uint32_t lattice_key(glm::ivec3 c) {
  return static_cast<std::uint32_t>(c.x) * key_x + static_cast<std::uint32_t>(c.y) * key_y +
         static_cast<std::uint32_t>(c.z) * key_z;
}

std::uint32_t offset_key(glm::vec3 o) {
  return (o.x != 0.0f ? key_x : 0u) + (o.y != 0.0f ? key_y : 0u) + (o.z != 0.0f ? key_z : 0u);
}

// `key` is the corner's c · K.
float corner_contribution(std::uint32_t key, glm::vec3 d) {
  float t = std::max(0.5f - (d.x * d.x + d.y * d.y + d.z * d.z), 0.0f);
  t *= t;
  return t * t * gradient_dot(mix32(key), d);
}

float smoothstep01(float edge0, float edge1, float x) {
  const float t = std::clamp((x - edge0) / (edge1 - edge0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

}  // namespace

std::uint32_t lattice_hash(glm::ivec3 corner) { return mix32(lattice_key(corner)); }

float simplex_noise(glm::vec3 p) {
  constexpr float f3 = 1.0f / 3.0f;
  constexpr float g3 = 1.0f / 6.0f;
  // Every expression below has the same operation order as noise.glsl (marked precise there),
  // so the two round identically except for the driver's transcendental-free float ops.
  const float s = (p.x + p.y + p.z) * f3;
  const glm::vec3 cell{std::floor(p.x + s), std::floor(p.y + s), std::floor(p.z + s)};
  const float t = (cell.x + cell.y + cell.z) * g3;
  const glm::vec3 d0{p.x - (cell.x - t), p.y - (cell.y - t), p.z - (cell.z - t)};
  // Which of the six simplices of the skewed cube: rank the coordinates. The third comparison
  // is strict so that ties (x = y = z included) still pick one valid simplex.
  const glm::vec3 g{d0.x >= d0.y ? 1.0f : 0.0f, d0.y >= d0.z ? 1.0f : 0.0f, d0.z > d0.x ? 1.0f : 0.0f};
  const glm::vec3 l = glm::vec3(1.0f) - g;
  const glm::vec3 o1{std::min(g.x, l.z), std::min(g.y, l.x), std::min(g.z, l.y)};
  const glm::vec3 o2{std::max(g.x, l.z), std::max(g.y, l.x), std::max(g.z, l.y)};
  const glm::vec3 d1{d0.x - o1.x + g3, d0.y - o1.y + g3, d0.z - o1.z + g3};
  const glm::vec3 d2{d0.x - o2.x + 2.0f * g3, d0.y - o2.y + 2.0f * g3, d0.z - o2.z + 2.0f * g3};
  const glm::vec3 d3{d0.x - 1.0f + 3.0f * g3, d0.y - 1.0f + 3.0f * g3, d0.z - 1.0f + 3.0f * g3};
  const glm::ivec3 c{static_cast<int>(cell.x), static_cast<int>(cell.y), static_cast<int>(cell.z)};
  const std::uint32_t key = lattice_key(c);
  const float n = corner_contribution(key, d0) + corner_contribution(key + offset_key(o1), d1) +
                  corner_contribution(key + offset_key(o2), d2) +
                  corner_contribution(key + (key_x + key_y + key_z), d3);
  return std::clamp(simplex_scale * n, -1.0f, 1.0f);
}

glm::vec3 procedural_noise_input(const ProceduralTexture& texture, glm::vec3 p) {
  glm::vec3 q = texture.frequency * p + texture.displacement;
  if (texture.distortion != 0.0f) {
    const float w = simplex_noise(q * distortion_frequency + distortion_offset);
    q += glm::vec3(texture.distortion * w);
  }
  return q;
}

bool has_constant_noise(const ProceduralTexture& texture) { return texture.frequency == glm::vec3(0.0f); }

float constant_noise(const ProceduralTexture& texture) {
  // frequency · p + displacement is the displacement for every finite p.
  return simplex_noise(procedural_noise_input(texture, glm::vec3(0.0f)));
}

bool is_zero_everywhere(const ProceduralTexture& texture) {
  if (texture.threshold > 1.0f) return true;
  if (!has_constant_noise(texture)) return false;
  // effective_threshold() never falls below the threshold.
  const float n = constant_noise(texture);
  return n < texture.threshold || !(texture.sharpness * n > 0.0f);
}

float bounds_depth(const ProceduralTexture& texture, glm::vec3 p) {
  const glm::vec3 below = p - texture.bounds_min;
  const glm::vec3 above = texture.bounds_max - p;
  return std::min({below.x, below.y, below.z, above.x, above.y, above.z});
}

float effective_threshold(const ProceduralTexture& texture, glm::vec3 p) {
  const float depth = bounds_depth(texture, p);
  const float inside =
      texture.bounds_falloff > 0.0f ? smoothstep01(0.0f, texture.bounds_falloff, depth) : (depth > 0.0f ? 1.0f : 0.0f);
  const float top = std::max(texture.threshold, 1.0f);
  return texture.threshold + (top - texture.threshold) * (1.0f - inside);
}

float procedural_value(const ProceduralTexture& texture, glm::vec3 p) {
  if (bounds_depth(texture, p) <= 0.0f) return 0.0f;
  const float n = simplex_noise(procedural_noise_input(texture, p));
  const float kept = n >= effective_threshold(texture, p) ? n : 0.0f;
  return std::clamp(texture.sharpness * kept, 0.0f, 1.0f);
}

}  // namespace herd::render
