// The coat painter: rasterise the mesh once in UV space, interpolate per texel what the shading
// needs (position, normal, hair direction, baked occlusion, part weights), shade every covered
// texel, then extend the result beyond the UV charts. Noise is evaluated in model space, so the
// two sides of a UV seam (same 3D point) get the same hair and the seams do not show.
#include "herd/anim/horse_coat.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <numbers>
#include <unordered_map>
#include <vector>

#include "herd/anim/uv_raster.hpp"

namespace herd::anim {

namespace {

// ---------------------------------------------------------------------------------------------
// Seeded gradient noise (improved-Perlin style, quintic fade), values in about [-1, 1].

std::uint32_t mix32(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x21f0aaadu;
  x ^= x >> 15;
  x *= 0x735a2d97u;
  x ^= x >> 15;
  return x;
}

std::uint32_t lattice(int x, int y, int z, std::uint32_t seed) {
  // One avalanche over distinct odd multipliers is enough for visual noise and keeps it cheap.
  return mix32((static_cast<std::uint32_t>(x) * 0x8da6b343u) ^ (static_cast<std::uint32_t>(y) * 0xd8163841u) ^
               (static_cast<std::uint32_t>(z) * 0xcb1ab31fu) ^ seed);
}

float grad(std::uint32_t h, float x, float y, float z) {
  // The 12 cube-edge directions (16 codes, 4 repeated).
  h &= 15u;
  const float u = h < 8u ? x : y;
  const float v = h < 4u ? y : (h == 12u || h == 14u ? x : z);
  return ((h & 1u) != 0u ? -u : u) + ((h & 2u) != 0u ? -v : v);
}

float fade(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }

float noise3(glm::vec3 p, std::uint32_t seed) {
  const glm::vec3 f = glm::floor(p);
  const int x = static_cast<int>(f.x);
  const int y = static_cast<int>(f.y);
  const int z = static_cast<int>(f.z);
  const glm::vec3 d = p - f;
  const float u = fade(d.x);
  const float v = fade(d.y);
  const float w = fade(d.z);
  auto g = [&](int i, int j, int k) {
    return grad(lattice(x + i, y + j, z + k, seed), d.x - static_cast<float>(i), d.y - static_cast<float>(j),
                d.z - static_cast<float>(k));
  };
  const float x00 = std::lerp(g(0, 0, 0), g(1, 0, 0), u);
  const float x10 = std::lerp(g(0, 1, 0), g(1, 1, 0), u);
  const float x01 = std::lerp(g(0, 0, 1), g(1, 0, 1), u);
  const float x11 = std::lerp(g(0, 1, 1), g(1, 1, 1), u);
  return std::lerp(std::lerp(x00, x10, v), std::lerp(x01, x11, v), w);
}

float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

glm::vec3 safe_normalize(glm::vec3 v, glm::vec3 fallback) {
  const float l2 = glm::dot(v, v);
  return l2 > 1e-20f ? v / std::sqrt(l2) : fallback;
}

// ---------------------------------------------------------------------------------------------
// Hair streaks: noise stretched along the hair. A stretch along a direction that changes over
// the surface would shear the noise, so it is computed along a few fixed directions in the
// horse's side plane (YZ, where nearly all its hair lies) and blended between the two nearest.

constexpr int streak_bases = 12;  // 15° apart: two blended fields never read as a cross-hatch

struct StreakStyle {
  float cross_frequency;  // cycles per metre across the hair, finest octave
  float stretch;          // how many times longer than wide a streak is
  int octaves;
  std::uint32_t seed;
};

// Single-octave gradient noise has a standard deviation of about 0.27; streak sums are scaled
// to about 1 so the shading below reads as "so many standard deviations of hair contrast".
constexpr float noise_sd = 0.27f;

struct StreakAxes {
  std::array<glm::vec2, streak_bases> along;  // (y, z) components of each basis direction
  StreakAxes() {
    for (int k = 0; k < streak_bases; ++k) {
      const double angle = k * std::numbers::pi / streak_bases;
      along[static_cast<std::size_t>(k)] =
          glm::vec2(static_cast<float>(std::sin(angle)), static_cast<float>(std::cos(angle)));
    }
  }
};

const StreakAxes& streak_axes() {
  static const StreakAxes axes;
  return axes;
}

float streak_basis(glm::vec3 p, int k, float footprint, const StreakStyle& style) {
  const glm::vec2 a = streak_axes().along[static_cast<std::size_t>(k)];
  const float along = p.y * a.x + p.z * a.y;
  const float across = p.y * a.y - p.z * a.x;
  const glm::vec3 q(along / style.stretch, across, p.x);
  float sum = 0.0f;
  float norm = 0.0f;
  float frequency = style.cross_frequency;
  float amplitude = 1.0f;
  for (int o = 0; o < style.octaves; ++o) {
    // Octaves finer than the texel grid can carry are faded out instead of aliasing.
    const float keep = 1.0f - smoothstep(0.3f, 0.5f, frequency * footprint);
    if (keep > 0.0f) {
      sum += keep * amplitude *
             noise3(q * frequency, style.seed + static_cast<std::uint32_t>(k * 977 + o * 131));
    }
    norm += amplitude * amplitude;
    frequency *= 0.5f;
    amplitude *= 0.7f;
  }
  return sum / (noise_sd * std::sqrt(norm));
}

float streaks(glm::vec3 p, glm::vec3 hair, float footprint, const StreakStyle& style) {
  float angle = std::atan2(hair.y, hair.z);  // the axis matters, not the sign
  if (angle < 0.0f) angle += std::numbers::pi_v<float>;
  const float s = angle / (std::numbers::pi_v<float> / streak_bases);
  const int k0 = std::min(static_cast<int>(s), streak_bases - 1);
  const int k1 = (k0 + 1) % streak_bases;
  // Blended only near the middle between two bases: most texels need one field.
  const float w1 = smoothstep(0.2f, 0.8f, s - static_cast<float>(k0));
  const float w0 = 1.0f - w1;
  float v = 0.0f;
  if (w0 > 1e-3f) v += w0 * streak_basis(p, k0, footprint, style);
  if (w1 > 1e-3f) v += w1 * streak_basis(p, k1, footprint, style);
  // Two independent fields averaged lose contrast; rescale to keep the streaks as strong.
  return v / std::sqrt(w0 * w0 + w1 * w1);
}

// ---------------------------------------------------------------------------------------------
// What each part is painted as.

enum class Material : std::uint8_t { coat, muzzle, mane_tail, hoof };
constexpr int material_count = 4;

Material material_of(HorsePart part) {
  switch (part) {
    case HorsePart::muzzle:
      return Material::muzzle;
    case HorsePart::mane:
    case HorsePart::tail:
      return Material::mane_tail;
    case HorsePart::hoof:
      return Material::hoof;
    default:
      return Material::coat;
  }
}

// Model-space hair flow of a part, for meshes that bring no hair directions of their own.
glm::vec3 default_hair(HorsePart part) {
  switch (part) {
    case HorsePart::body:
    case HorsePart::belly:
      return {0.0f, -0.3f, -1.0f};
    case HorsePart::neck:
      return {0.0f, -1.0f, -0.6f};
    case HorsePart::head:
    case HorsePart::muzzle:
    case HorsePart::eye:
      return {0.0f, -1.0f, 0.5f};
    case HorsePart::ear:
      return {0.0f, 1.0f, 0.0f};
    case HorsePart::tail:
      return {0.0f, -1.0f, -0.3f};
    default:
      return {0.0f, -1.0f, 0.0f};
  }
}

// sRGB colours, chosen as mid-tones: the lightness filter (±0.25 brightness, 0.6–1.4 contrast)
// and desaturation can then reach black, white, grey and dun without clipping the detail.
constexpr glm::vec3 coat_colour{0.62f, 0.41f, 0.245f};
constexpr glm::vec3 coat_light_hair{0.70f, 0.52f, 0.34f};
constexpr glm::vec3 mane_colour{0.19f, 0.13f, 0.095f};
constexpr glm::vec3 mane_light_hair{0.36f, 0.27f, 0.21f};
constexpr glm::vec3 hoof_colour{0.24f, 0.22f, 0.205f};
constexpr glm::vec3 muzzle_colour{0.31f, 0.235f, 0.20f};
constexpr glm::vec3 eye_colour{0.045f, 0.035f, 0.03f};
constexpr glm::vec3 iris_colour{0.20f, 0.11f, 0.055f};
constexpr glm::vec3 nostril_colour{0.07f, 0.055f, 0.05f};

// ---------------------------------------------------------------------------------------------
// Per-vertex preparation.

struct TriangleInfo {
  glm::vec2 grad[3];  // gradient of each barycentric weight per texel
  glm::vec3 du;       // model-space metres per texel step in x
  glm::vec3 dv;       // ... and in y
  float footprint;    // metres per texel (square root of the area ratio)
  float area_model;   // square metres
  float area_texels;
};

std::vector<TriangleInfo> triangle_infos(const CoatMesh& mesh, float size) {
  std::vector<TriangleInfo> out(mesh.indices.size() / 3);
  for (std::size_t t = 0; t < out.size(); ++t) {
    const std::uint32_t* i = &mesh.indices[3 * t];
    const glm::vec2 q0 = mesh.uvs[i[0]] * size;
    const glm::vec2 q1 = mesh.uvs[i[1]] * size;
    const glm::vec2 q2 = mesh.uvs[i[2]] * size;
    const glm::vec3 p0 = mesh.positions[i[0]];
    const glm::vec3 e1 = mesh.positions[i[1]] - p0;
    const glm::vec3 e2 = mesh.positions[i[2]] - p0;
    const glm::vec2 d1 = q1 - q0;
    const glm::vec2 d2 = q2 - q0;
    const float det = d1.x * d2.y - d1.y * d2.x;
    TriangleInfo& info = out[t];
    if (std::abs(det) < 1e-12f) {
      info = TriangleInfo{};
      continue;
    }
    const float inv = 1.0f / det;
    // λ1 and λ2 as linear functions of texel position; λ0 = 1 − λ1 − λ2.
    const glm::vec2 g1 = glm::vec2(d2.y, -d2.x) * inv;
    const glm::vec2 g2 = glm::vec2(-d1.y, d1.x) * inv;
    info.grad[0] = -g1 - g2;
    info.grad[1] = g1;
    info.grad[2] = g2;
    info.du = e1 * g1.x + e2 * g2.x;
    info.dv = e1 * g1.y + e2 * g2.y;
    const float area3 = 0.5f * glm::length(glm::cross(e1, e2));
    info.area_model = area3;
    info.area_texels = 0.5f * std::abs(det);
    info.footprint = std::sqrt(area3 / info.area_texels);
  }
  return out;
}

// Model-space hair direction per vertex: the UV direction carried through the surface's UV
// Jacobian, averaged over the vertex's triangles (a seam vertex only sees its own chart).
std::vector<glm::vec3> vertex_hair(const CoatMesh& mesh, const std::vector<TriangleInfo>& tris) {
  const std::size_t n = mesh.positions.size();
  std::vector<glm::vec3> hair(n, glm::vec3(0.0f));
  if (mesh.hair_direction_uv.empty()) {
    for (std::size_t v = 0; v < n; ++v) hair[v] = default_hair(mesh.parts[v]);
  } else {
    for (std::size_t t = 0; t < tris.size(); ++t) {
      const float weight = tris[t].footprint;  // larger triangles say more about the flow
      for (int c = 0; c < 3; ++c) {
        const std::uint32_t v = mesh.indices[3 * t + c];
        const glm::vec2 d = mesh.hair_direction_uv[v];
        hair[v] += weight * safe_normalize(tris[t].du * d.x + tris[t].dv * d.y, glm::vec3(0.0f));
      }
    }
  }
  for (std::size_t v = 0; v < n; ++v) hair[v] = safe_normalize(hair[v], glm::vec3(0.0f, -1.0f, 0.0f));
  return hair;
}

// One vertex index per distinct position: a UV seam splits vertices, and whatever is smoothed
// over the surface must flow across the seam as if it were not there.
std::vector<std::uint32_t> weld_by_position(const CoatMesh& mesh) {
  std::vector<std::uint32_t> welded(mesh.positions.size());
  std::unordered_map<std::uint64_t, std::uint32_t> first;
  const auto q = [](float x) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::lround(x * 1e4f)) & 0x1fffff);
  };
  for (std::size_t v = 0; v < welded.size(); ++v) {
    const glm::vec3 p = mesh.positions[v];
    const std::uint64_t key = q(p.x) | (q(p.y) << 21) | (q(p.z) << 42);
    welded[v] = first.try_emplace(key, static_cast<std::uint32_t>(v)).first->second;
  }
  return welded;
}

// Averages each vertex with its edge neighbours, `passes` times, over the welded surface.
void smooth_along_edges(std::vector<float>& values, const CoatMesh& mesh,
                        const std::vector<std::uint32_t>& welded, int passes) {
  const std::size_t n = values.size();
  std::vector<float> sum(n);
  std::vector<float> count(n);
  for (int pass = 0; pass < passes; ++pass) {
    std::fill(sum.begin(), sum.end(), 0.0f);
    std::fill(count.begin(), count.end(), 0.0f);
    for (std::size_t v = 0; v < n; ++v) {
      sum[welded[v]] += values[v];
      count[welded[v]] += 1.0f;
    }
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = mesh.indices[t + static_cast<std::size_t>(k)];
        const std::uint32_t b = mesh.indices[t + static_cast<std::size_t>((k + 1) % 3)];
        sum[welded[a]] += values[b];
        count[welded[a]] += 1.0f;
        sum[welded[b]] += values[a];
        count[welded[b]] += 1.0f;
      }
    }
    for (std::size_t v = 0; v < n; ++v) values[v] = sum[welded[v]] / count[welded[v]];
  }
}

// Baked ambient occlusion per vertex, from surface elements treated as disks (the point-based
// approximation): inner legs, the belly between the legs, under the jaw and inside the ears get
// darker. Vertex areas are merged into elements on a coarse grid; occlusion is computed between
// elements (O(cells²), independent of the vertex count), handed to their vertices and smoothed
// along the mesh's edges so the grid does not show.
std::vector<float> vertex_occlusion(const CoatMesh& mesh, const std::vector<std::uint32_t>& welded) {
  const std::size_t n = mesh.positions.size();
  std::vector<float> area(n, 0.0f);
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const glm::vec3 a = mesh.positions[mesh.indices[t]];
    const glm::vec3 b = mesh.positions[mesh.indices[t + 1]];
    const glm::vec3 c = mesh.positions[mesh.indices[t + 2]];
    const float third = glm::length(glm::cross(b - a, c - a)) / 6.0f;
    for (int k = 0; k < 3; ++k) area[mesh.indices[t + k]] += third;
  }
  struct Element {
    glm::vec3 position{0.0f};
    glm::vec3 normal{0.0f};
    float area = 0.0f;
  };
  constexpr float cell = 0.05f;
  std::vector<Element> elements;
  std::vector<std::size_t> element_of(n, 0);
  std::unordered_map<std::uint64_t, std::size_t> cell_of;
  for (std::size_t v = 0; v < n; ++v) {
    const glm::vec3 p = mesh.positions[v];
    const glm::vec3 nrm = mesh.normals[v];
    const auto key_part = [](float x) {
      return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(x / cell)) & 0xfffff);
    };
    // Surfaces facing apart in one cell (both sides of a thin ear or of the tail) stay apart.
    const std::uint64_t dir = (nrm.x > 0 ? 1u : 0u) | (nrm.y > 0 ? 2u : 0u) | (nrm.z > 0 ? 4u : 0u);
    const std::uint64_t key = key_part(p.x) | (key_part(p.y) << 20) | (key_part(p.z) << 40) | (dir << 60);
    auto [it, inserted] = cell_of.try_emplace(key, elements.size());
    if (inserted) elements.emplace_back();
    Element& e = elements[it->second];
    const float w = std::max(area[v], 1e-12f);
    e.position += w * p;
    e.normal += w * nrm;
    e.area += w;
    element_of[v] = it->second;
  }
  for (Element& e : elements) {
    e.position /= e.area;
    e.normal = safe_normalize(e.normal, glm::vec3(0.0f, 1.0f, 0.0f));
  }
  std::vector<float> element_occlusion(elements.size(), 0.0f);
  for (std::size_t r = 0; r < elements.size(); ++r) {
    const glm::vec3 p = elements[r].position;
    const glm::vec3 nrm = elements[r].normal;
    float sum = 0.0f;
    for (const Element& e : elements) {
      const glm::vec3 d = e.position - p;
      const float r2 = glm::dot(d, d);
      if (r2 < 0.25f * cell * cell) continue;  // the receiver's own neighbourhood
      const float inv_r = 1.0f / std::sqrt(r2);
      const float facing_receiver = glm::dot(nrm, d) * inv_r;
      const float facing_emitter = -glm::dot(e.normal, d) * inv_r;
      if (facing_receiver <= 0.0f || facing_emitter <= 0.0f) continue;
      const float solid = 1.0f - 1.0f / std::sqrt(1.0f + e.area / (std::numbers::pi_v<float> * r2));
      sum += solid * facing_receiver * std::min(1.0f, 2.0f * facing_emitter);
    }
    element_occlusion[r] = std::min(sum, 1.0f);
  }
  std::vector<float> occlusion(n);
  for (std::size_t v = 0; v < n; ++v) occlusion[v] = element_occlusion[element_of[v]];
  smooth_along_edges(occlusion, mesh, welded, 3);
  return occlusion;
}

// Low-frequency coat variation (a few centimetres and up) per vertex: interpolated per texel
// instead of evaluated there, since the mesh is far denser than these patches.
std::vector<float> vertex_patches(const CoatMesh& mesh, std::uint32_t seed) {
  std::vector<float> out(mesh.positions.size());
  for (std::size_t v = 0; v < out.size(); ++v) {
    const glm::vec3 p = mesh.positions[v];
    out[v] = (0.7f * noise3(p * 2.2f, seed + 11u) + 0.5f * noise3(p * 6.5f, seed + 12u)) / noise_sd;
  }
  return out;
}

// An eye: centre and radius of the dark eyeball painted at a landmark.
struct Eye {
  glm::vec3 centre;
  float radius;
};

float eye_radius(const CoatMesh& mesh, glm::vec3 centre) {
  // The eyeball fills the middle of the part's patch around the landmark.
  float sum = 0.0f;
  int count = 0;
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    if (mesh.parts[v] != HorsePart::eye) continue;
    const float d = glm::distance(mesh.positions[v], centre);
    if (d > 0.12f) continue;  // the other eye
    sum += d;
    ++count;
  }
  const float mean = count > 0 ? sum / static_cast<float>(count) : 0.03f;
  return std::clamp(0.9f * mean, 0.012f, 0.035f);
}

// Frame of the face front, where the forehead mask lies.
struct Face {
  glm::vec3 origin;  // the forehead landmark
  glm::vec3 down;    // along the face toward the nostrils
  glm::vec3 front;   // out of the face
  glm::vec3 side;
  glm::vec3 nose;  // between the nostrils
  float length;    // forehead to nostrils
};

Face face_frame(const CoatMesh& mesh) {
  const HorseLandmarks& lm = mesh.landmarks;
  Face f{};
  f.origin = lm.forehead;
  const glm::vec3 nose = 0.5f * (lm.nostril_left + lm.nostril_right);
  const glm::vec3 eyes = 0.5f * (lm.eye_left + lm.eye_right);
  // Out of the face: the surface normal at the forehead, else away from between the eyes.
  f.front = safe_normalize(lm.forehead - eyes, glm::vec3(0.0f, 0.0f, 1.0f));
  float nearest = 0.05f;
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const HorsePart part = mesh.parts[v];
    if (part != HorsePart::head && part != HorsePart::eye && part != HorsePart::muzzle) continue;
    const float d = glm::distance(mesh.positions[v], lm.forehead);
    if (d < nearest) {
      nearest = d;
      f.front = safe_normalize(mesh.normals[v], f.front);
    }
  }
  const glm::vec3 to_nose = nose - lm.forehead;
  f.down = safe_normalize(to_nose - f.front * glm::dot(to_nose, f.front), glm::vec3(0.0f, -1.0f, 0.0f));
  f.side = safe_normalize(glm::cross(f.down, f.front), glm::vec3(1.0f, 0.0f, 0.0f));
  f.length = std::max(glm::dot(to_nose, f.down), 0.05f);
  f.nose = nose;
  return f;
}

// ---------------------------------------------------------------------------------------------
// Per-texel shading.

constexpr int out_channels = 6;  // r, g, b, coat, mane_tail, forehead

// What the shading knows about the surface at a texel.
struct Surface {
  glm::vec3 position;
  glm::vec3 normal;
  glm::vec3 hair;  // unit, in the tangent plane
  float footprint;
  float occlusion;
  float patches;
};

struct Painter {
  const CoatMesh& mesh;
  const std::vector<TriangleInfo>& tris;
  const std::vector<glm::vec3>& hair;
  const std::vector<float>& occlusion;
  const std::vector<float>& patches;
  const std::vector<float>& near_muzzle;
  std::array<Eye, 2> eyes;
  Face face;
  StreakStyle coat_hair;
  StreakStyle coarse_hair;
  StreakStyle mane_hair;
  StreakStyle hoof_lines;
  std::uint32_t seed;

  // Colour of one material at a texel, before the geometric features (eyes, nostrils).
  glm::vec3 material_colour(Material m, const Surface& at) const {
    const glm::vec3 p = at.position;
    const glm::vec3 h = at.hair;
    const float footprint = at.footprint;
    const float up = at.normal.y;
    // Baked light: lit from above, darker underneath and in occluded creases.
    float shade = 1.0f + 0.07f * up - 0.10f * std::max(-up, 0.0f) * std::max(-up, 0.0f);
    shade *= 1.0f - 0.55f * at.occlusion;
    switch (m) {
      case Material::coat: {
        const float fine = streaks(p, h, footprint, coat_hair);
        const float clump = streaks(p, h, footprint, coarse_hair);
        const float patches = at.patches;
        // Thin darker partings where hair clumps meet.
        const float parting = 1.0f - smoothstep(0.0f, 0.2f, std::abs(clump));
        const float lum = 1.0f + 0.075f * fine + 0.02f * clump + 0.03f * patches - 0.025f * parting;
        const glm::vec3 c =
            glm::mix(coat_colour, coat_light_hair, std::clamp(0.08f * fine + 0.04f * patches, 0.0f, 0.3f));
        return c * lum * shade;
      }
      case Material::mane_tail: {
        const float strands = streaks(p, h, footprint, mane_hair);
        const float locks = streaks(p, h, footprint, coarse_hair);
        const float lum = std::max(0.25f, 1.0f + 0.28f * strands + 0.18f * locks);
        const glm::vec3 c =
            glm::mix(mane_colour, mane_light_hair, 0.6f * smoothstep(0.8f, 2.4f, strands + 0.5f * locks));
        return c * lum * shade;
      }
      case Material::hoof: {
        const float lines = streaks(p, h, footprint, hoof_lines);
        const float sheen = noise3(p * 25.0f, seed + 21u) / noise_sd;
        return hoof_colour * (1.0f + 0.12f * lines + 0.05f * sheen) * shade;
      }
      case Material::muzzle: {
        const float mottle =
            (0.6f * noise3(p * 40.0f, seed + 31u) + 0.4f * noise3(p * 110.0f, seed + 32u)) / noise_sd;
        const float fine = streaks(p, h, footprint, coat_hair);
        return muzzle_colour * (1.0f + 0.08f * mottle + 0.06f * fine) * shade;
      }
    }
    return coat_colour;
  }

  // Shades covered texel i of the raster into out[0..5].
  void shade(const UvRaster& raster, std::size_t i, float* out) const {
    const int t = raster.triangle[i];
    const glm::vec3 b = raster.barycentric[i];
    const std::uint32_t* idx = &mesh.indices[3 * static_cast<std::size_t>(t)];
    const TriangleInfo& tri = tris[static_cast<std::size_t>(t)];
    const glm::vec3 p =
        b.x * mesh.positions[idx[0]] + b.y * mesh.positions[idx[1]] + b.z * mesh.positions[idx[2]];
    const glm::vec3 n =
        safe_normalize(b.x * mesh.normals[idx[0]] + b.y * mesh.normals[idx[1]] + b.z * mesh.normals[idx[2]],
                       glm::vec3(0, 1, 0));
    glm::vec3 h = b.x * hair[idx[0]] + b.y * hair[idx[1]] + b.z * hair[idx[2]];
    h = safe_normalize(h - n * glm::dot(h, n), glm::vec3(0.0f, -1.0f, 0.0f));
    const float footprint = tri.footprint;
    const Surface at{p,
                     n,
                     h,
                     footprint,
                     b.x * occlusion[idx[0]] + b.y * occlusion[idx[1]] + b.z * occlusion[idx[2]],
                     b.x * patches[idx[0]] + b.y * patches[idx[1]] + b.z * patches[idx[2]]};

    // Weights of the materials and of the parts the features key on.
    std::array<float, material_count> wm{};
    std::array<glm::vec2, material_count> gm{};
    float w_eye = 0.0f;
    float w_face = 0.0f;
    float w_muzzle = 0.0f;
    for (int c = 0; c < 3; ++c) {
      const HorsePart part = mesh.parts[idx[c]];
      const auto m = static_cast<std::size_t>(material_of(part));
      wm[m] += b[c];
      gm[m] += tri.grad[c];
      if (part == HorsePart::eye) w_eye += b[c];
      if (part == HorsePart::head || part == HorsePart::eye || part == HorsePart::muzzle) w_face += b[c];
      if (part == HorsePart::muzzle) w_muzzle += b[c];
    }
    // The texel is the dominant material, blended toward the runner-up across the 0.5 line of
    // their weights; hair-to-hair borders get a ragged, strand-like edge.
    std::size_t m1 = 0;
    for (std::size_t m = 1; m < material_count; ++m)
      if (wm[m] > wm[m1]) m1 = m;
    std::size_t m2 = m1;
    for (std::size_t m = 0; m < material_count; ++m)
      if (m != m1 && wm[m] > 0.0f && (m2 == m1 || wm[m] > wm[m2])) m2 = m;
    std::array<float, material_count> membership{};
    glm::vec3 colour = material_colour(static_cast<Material>(m1), at);
    membership[m1] = 1.0f;
    if (m2 != m1) {
      const float t2 = wm[m2] / (wm[m1] + wm[m2]);
      // Soft over about two texels: the width follows how fast the weight changes per texel.
      const float k = std::clamp(1.2f * glm::length(gm[m2]), 0.02f, 0.5f);
      float jag = 0.0f;
      const bool mane_edge = m1 == static_cast<std::size_t>(Material::mane_tail) ||
                             m2 == static_cast<std::size_t>(Material::mane_tail);
      const bool hoof_edge =
          m1 == static_cast<std::size_t>(Material::hoof) || m2 == static_cast<std::size_t>(Material::hoof);
      if (!hoof_edge) jag = (mane_edge ? 0.2f : 0.1f) * streaks(p, h, footprint, mane_hair);
      const bool muzzle_edge = m1 == static_cast<std::size_t>(Material::muzzle) ||
                               m2 == static_cast<std::size_t>(Material::muzzle);
      // Skin shows through thinning hair toward the muzzle: a gradual edge there.
      const float width = muzzle_edge ? std::max(k, 0.3f) : k;
      const float blend = smoothstep(0.5f - width, 0.5f + width, t2 + jag);
      if (blend > 0.0f) {
        const glm::vec3 other = material_colour(static_cast<Material>(m2), at);
        colour = glm::mix(colour, other, blend);
        membership[m1] = 1.0f - blend;
        membership[m2] = blend;
      }
    }

    // The hair thins toward the muzzle, whose skin shows through more and more.
    const float muzzle_near =
        b.x * near_muzzle[idx[0]] + b.y * near_muzzle[idx[1]] + b.z * near_muzzle[idx[2]];
    if (muzzle_near > 0.0f && m1 != static_cast<std::size_t>(Material::muzzle)) {
      const float toward =
          0.85f * smoothstep(0.0f, 0.5f, muzzle_near) * membership[static_cast<std::size_t>(Material::coat)];
      colour = glm::mix(colour, material_colour(Material::muzzle, at), toward);
    }

    // Eyes: a dark, glossy eyeball with a brown rim and a highlight, in darker lids.
    float eyeball = 0.0f;
    if (w_eye > 0.0f) {
      for (const Eye& e : eyes) {
        const float d = glm::distance(p, e.centre) / e.radius;
        if (d > 1.8f) continue;
        const float lid = 1.0f - smoothstep(1.0f, 1.7f, d);
        colour *= 1.0f - 0.45f * lid * w_eye;
        const float ball = (1.0f - smoothstep(0.9f, 1.05f, d)) * std::min(1.0f, 2.0f * w_eye);
        if (ball <= 0.0f) continue;
        glm::vec3 c = glm::mix(eye_colour, iris_colour,
                               smoothstep(0.45f, 0.9f, d) * (1.0f - smoothstep(0.9f, 1.0f, d)));
        const glm::vec3 out_dir(e.centre.x >= 0.0f ? 1.0f : -1.0f, 0.0f, 0.0f);
        const glm::vec3 glint =
            e.centre + e.radius * 0.45f *
                           safe_normalize(0.6f * glm::vec3(0, 1, 0) + 0.5f * face.front + 0.3f * out_dir,
                                          glm::vec3(0, 1, 0));
        const float g = 1.0f - smoothstep(0.14f, 0.26f, glm::distance(p, glint) / e.radius);
        c = glm::mix(c, glm::vec3(0.85f, 0.86f, 0.88f), g);
        colour = glm::mix(colour, c, ball);
        eyeball = std::max(eyeball, ball);
      }
    }

    // Nostrils: dark comma-shaped openings at the landmarks.
    float nostril = 0.0f;
    if (w_muzzle > 0.0f) {
      for (const glm::vec3 c : {mesh.landmarks.nostril_left, mesh.landmarks.nostril_right}) {
        const glm::vec3 d = p - c;
        const float a = glm::dot(d, face.down) / 0.024f;
        const float s = glm::dot(d, face.side) / 0.012f;
        const float f = glm::dot(d, face.front) / 0.03f;
        const float r = std::sqrt(a * a + s * s + f * f);
        const float hole = (1.0f - smoothstep(0.7f, 1.0f, r)) * std::min(1.0f, 2.0f * w_muzzle);
        const float rim = (1.0f - smoothstep(1.0f, 1.6f, r)) * w_muzzle;
        colour *= 1.0f - 0.25f * rim;
        colour = glm::mix(colour, nostril_colour, hole);
        nostril = std::max(nostril, hole);
      }
    }

    // Forehead: the front of the face from above the eyes down to the nostrils.
    float forehead = 0.0f;
    if (w_face > 0.0f) {
      const glm::vec3 d = p - face.origin;
      const float a = glm::dot(d, face.down);
      const float s = std::abs(glm::dot(d, face.side));
      const float along =
          smoothstep(-0.09f, -0.05f, a) * (1.0f - smoothstep(face.length - 0.05f, face.length, a));
      const float half_width = std::lerp(0.075f, 0.045f, std::clamp(a / face.length, 0.0f, 1.0f));
      const float across = 1.0f - smoothstep(0.75f * half_width, half_width, s);
      const float facing = smoothstep(0.25f, 0.55f, glm::dot(n, face.front));
      forehead =
          along * across * facing * smoothstep(0.3f, 0.7f, w_face) * (1.0f - eyeball) * (1.0f - nostril);
    }

    out[0] = colour.r;
    out[1] = colour.g;
    out[2] = colour.b;
    out[3] = membership[static_cast<std::size_t>(Material::coat)] * (1.0f - eyeball);
    out[4] = membership[static_cast<std::size_t>(Material::mane_tail)];
    out[5] = forehead;
  }
};

// Fills every texel outside the charts, ring by ring, with the mean of its already-filled
// 8-neighbours: texels just outside a chart repeat its edge, farther ones its nearest charts.
void extend_beyond_charts(std::vector<float>& data, std::vector<std::uint8_t>& filled, int w, int h) {
  auto at = [w](int x, int y) {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
  };
  std::vector<std::size_t> frontier;
  std::vector<std::uint8_t> queued(filled.size(), 0);
  auto push_neighbours = [&](int x, int y, std::vector<std::size_t>& into) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx;
        const int ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const std::size_t j = at(nx, ny);
        if (filled[j] == 0 && queued[j] == 0) {
          queued[j] = 1;
          into.push_back(j);
        }
      }
  };
  bool any = false;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (filled[at(x, y)] != 0) {
        any = true;
        push_neighbours(x, y, frontier);
      }
  if (!any) return;
  std::vector<float> ring;
  std::vector<std::size_t> next;
  while (!frontier.empty()) {
    // Sorted so the fill order (and the float sums) never depend on discovery order.
    std::sort(frontier.begin(), frontier.end());
    ring.assign(frontier.size() * out_channels, 0.0f);
    for (std::size_t f = 0; f < frontier.size(); ++f) {
      const int x = static_cast<int>(frontier[f] % static_cast<std::size_t>(w));
      const int y = static_cast<int>(frontier[f] / static_cast<std::size_t>(w));
      float count = 0.0f;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx;
          const int ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          const std::size_t j = at(nx, ny);
          if (filled[j] == 0) continue;
          for (int c = 0; c < out_channels; ++c) ring[f * out_channels + c] += data[j * out_channels + c];
          count += 1.0f;
        }
      for (int c = 0; c < out_channels; ++c) ring[f * out_channels + c] /= count;
    }
    next.clear();
    for (std::size_t f = 0; f < frontier.size(); ++f) {
      std::copy_n(&ring[f * out_channels], out_channels, &data[frontier[f] * out_channels]);
      filled[frontier[f]] = 1;
    }
    for (std::size_t f : frontier)
      push_neighbours(static_cast<int>(f % static_cast<std::size_t>(w)),
                      static_cast<int>(f / static_cast<std::size_t>(w)), next);
    frontier.swap(next);
  }
}

Image make_image(std::string name, int size, int channels) {
  Image img;
  img.name = std::move(name);
  img.width = size;
  img.height = size;
  img.channels = channels;
  img.pixels.assign(
      static_cast<std::size_t>(size) * static_cast<std::size_t>(size) * static_cast<std::size_t>(channels),
      0);
  return img;
}

std::uint8_t to_byte(float v) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
}

}  // namespace

HorseCoat paint_coat(const CoatMesh& mesh, const CoatParams& params) {
  const std::size_t n = mesh.positions.size();
  assert(params.size > 0 && "paint_coat: size must be positive");
  assert(mesh.normals.size() == n && mesh.uvs.size() == n && mesh.parts.size() == n &&
         "paint_coat: every vertex needs a normal, a uv and a part");
  assert((mesh.hair_direction_uv.empty() || mesh.hair_direction_uv.size() == n) &&
         "paint_coat: hair directions are per vertex");
  assert(mesh.indices.size() % 3 == 0 && "paint_coat: indices must come in triples");
  const int size = params.size;

  const UvRaster raster = rasterize_uv(mesh.uvs, mesh.indices, size, size);
  const std::vector<TriangleInfo> tris = triangle_infos(mesh, static_cast<float>(size));
  const std::vector<glm::vec3> hair = vertex_hair(mesh, tris);
  const std::vector<std::uint32_t> welded = weld_by_position(mesh);
  const std::vector<float> occlusion = vertex_occlusion(mesh, welded);
  // How close to the muzzle each vertex is, as a gradient a few centimetres wide.
  std::vector<float> near_muzzle(n);
  for (std::size_t v = 0; v < n; ++v) near_muzzle[v] = mesh.parts[v] == HorsePart::muzzle ? 1.0f : 0.0f;
  smooth_along_edges(near_muzzle, mesh, welded, 8);
  const std::vector<float> patches = vertex_patches(mesh, params.seed * 7919u + 6u);

  // The finest streaks are about three texels wide at the atlas's mean texel density.
  double area3 = 0.0;
  double area_px = 0.0;
  for (const TriangleInfo& t : tris) {
    area3 += t.area_model;
    area_px += t.area_texels;
  }
  const float mean_footprint = area_px > 0.0 ? static_cast<float>(std::sqrt(area3 / area_px)) : 0.003f;
  const float fine = 0.33f / mean_footprint;

  Painter painter{mesh,
                  tris,
                  hair,
                  occlusion,
                  patches,
                  near_muzzle,
                  {},
                  face_frame(mesh),
                  StreakStyle{fine, 8.0f, 2, params.seed * 7919u + 1u},
                  StreakStyle{fine * 0.2f, 5.0f, 1, params.seed * 7919u + 2u},
                  StreakStyle{fine * 0.8f, 30.0f, 4, params.seed * 7919u + 3u},
                  StreakStyle{fine * 0.3f, 40.0f, 3, params.seed * 7919u + 4u},
                  params.seed * 7919u + 5u};
  painter.eyes = {Eye{mesh.landmarks.eye_left, eye_radius(mesh, mesh.landmarks.eye_left)},
                  Eye{mesh.landmarks.eye_right, eye_radius(mesh, mesh.landmarks.eye_right)}};

  const std::size_t texels = static_cast<std::size_t>(size) * static_cast<std::size_t>(size);
  std::vector<float> data(texels * out_channels, 0.0f);
  std::vector<std::uint8_t> filled(texels, 0);
  for (std::size_t i = 0; i < texels; ++i) {
    if (raster.triangle[i] < 0 || tris[static_cast<std::size_t>(raster.triangle[i])].footprint <= 0.0f)
      continue;
    painter.shade(raster, i, &data[i * out_channels]);
    filled[i] = 1;
  }
  extend_beyond_charts(data, filled, size, size);

  HorseCoat coat{make_image("base_coat", size, 3), make_image("coat", size, 1),
                 make_image("mane_tail", size, 1), make_image("forehead", size, 1)};
  for (std::size_t i = 0; i < texels; ++i) {
    const float* d = &data[i * out_channels];
    coat.base.pixels[3 * i] = to_byte(d[0]);
    coat.base.pixels[3 * i + 1] = to_byte(d[1]);
    coat.base.pixels[3 * i + 2] = to_byte(d[2]);
    coat.coat_mask.pixels[i] = to_byte(d[3]);
    coat.mane_tail_mask.pixels[i] = to_byte(d[4]);
    coat.forehead_mask.pixels[i] = to_byte(d[5]);
  }
  return coat;
}

HorseCoat paint_horse_coat(const HorseBody& body, int size) {
  const Primitive& m = body.mesh;
  CoatMesh mesh{m.positions,   m.normals, m.uvs, m.indices, body.vertex_part, body.hair_direction_uv,
                body.landmarks};
  return paint_coat(mesh, CoatParams{size, 1});
}

}  // namespace herd::anim
