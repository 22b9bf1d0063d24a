#pragma once
// A small stand-in for a horse, for the coat painter's tests: a few flat, subdivided charts with
// known UV rectangles, part labels, hair directions and landmarks.

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "herd/anim/horse.hpp"
#include "herd/anim/horse_coat.hpp"

namespace herd::anim::testing {

/// One flat chart: model-space corner and edge vectors mapped onto a UV rectangle.
struct SyntheticChart {
  glm::vec3 origin;   ///< model point at uv_min
  glm::vec3 along_u;  ///< model vector from uv_min to (uv_max.x, uv_min.y)
  glm::vec3 along_v;  ///< model vector from uv_min to (uv_min.x, uv_max.y)
  glm::vec2 uv_min;
  glm::vec2 uv_max;
  glm::vec2 hair_uv;  ///< hair direction in UV space
};

struct SyntheticHorse {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec2> uvs;
  std::vector<std::uint32_t> indices;
  std::vector<HorsePart> parts;
  std::vector<glm::vec2> hair;
  HorseLandmarks landmarks;
  std::vector<SyntheticChart> charts;

  /// The painter's view of it.
  [[nodiscard]] CoatMesh view() const {
    return CoatMesh{positions, normals, uvs, indices, parts, hair, landmarks};
  }

  /// Model point of a chart at local (s, t) in [0,1]².
  [[nodiscard]] glm::vec3 point(int chart, float s, float t) const {
    const SyntheticChart& c = charts[static_cast<std::size_t>(chart)];
    return c.origin + s * c.along_u + t * c.along_v;
  }
  /// UV of a chart at local (s, t).
  [[nodiscard]] glm::vec2 uv(int chart, float s, float t) const {
    const SyntheticChart& c = charts[static_cast<std::size_t>(chart)];
    return c.uv_min + glm::vec2(s, t) * (c.uv_max - c.uv_min);
  }

  /// Adds a chart subdivided into n×n quads; `label` names the part at each model point.
  template <class Label>
  void add_chart(const SyntheticChart& c, int n, Label label) {
    charts.push_back(c);
    const auto base = static_cast<std::uint32_t>(positions.size());
    const glm::vec3 normal = glm::normalize(glm::cross(c.along_v, c.along_u));
    for (int j = 0; j <= n; ++j) {
      for (int i = 0; i <= n; ++i) {
        const float s = static_cast<float>(i) / static_cast<float>(n);
        const float t = static_cast<float>(j) / static_cast<float>(n);
        const glm::vec3 p = c.origin + s * c.along_u + t * c.along_v;
        positions.push_back(p);
        normals.push_back(normal);
        uvs.push_back(c.uv_min + glm::vec2(s, t) * (c.uv_max - c.uv_min));
        parts.push_back(label(p));
        hair.push_back(c.hair_uv);
      }
    }
    const auto row = static_cast<std::uint32_t>(n + 1);
    for (std::uint32_t j = 0; j < static_cast<std::uint32_t>(n); ++j) {
      for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(n); ++i) {
        const std::uint32_t a = base + j * row + i;
        indices.insert(indices.end(), {a, a + 1, a + row + 1, a, a + row + 1, a + row});
      }
    }
  }
};

/// Chart indices of make_synthetic_horse().
enum SyntheticChartId : int { body_back = 0, body_front, leg, tail, hoof, face, cheek };

/// Body side in two charts sharing a seam at z = 0 (mane along its top), a leg, the tail, a hoof,
/// the face front (head above, muzzle below) and the left cheek with the eye.
inline SyntheticHorse make_synthetic_horse() {
  SyntheticHorse h;
  const float mane_from = 1.44f;
  auto body = [&](glm::vec3 p) { return p.y >= mane_from ? HorsePart::mane : HorsePart::body; };
  // Left side (+X) seen from outside: u runs toward the tail (-Z), v down (-Y). Hair flows back.
  h.add_chart({{0.3f, 1.5f, 0.0f},
               {0.0f, 0.0f, -0.7f},
               {0.0f, -0.6f, 0.0f},
               {0.53f, 0.04f},
               {0.96f, 0.42f},
               {1.0f, 0.0f}},
              12, body);
  h.add_chart({{0.3f, 1.5f, 0.7f},
               {0.0f, 0.0f, -0.7f},
               {0.0f, -0.6f, 0.0f},
               {0.04f, 0.04f},
               {0.47f, 0.42f},
               {1.0f, 0.0f}},
              12, body);
  // Leg, outer face: u toward the tail, v down; hair flows down.
  h.add_chart({{0.2f, 0.9f, 0.6f},
               {0.0f, 0.0f, -0.2f},
               {0.0f, -0.6f, 0.0f},
               {0.04f, 0.48f},
               {0.14f, 0.96f},
               {0.0f, 1.0f}},
              6, [](glm::vec3) { return HorsePart::leg_upper; });
  h.add_chart({{0.05f, 1.3f, -0.8f},
               {-0.1f, 0.0f, 0.0f},
               {0.0f, -0.7f, 0.0f},
               {0.20f, 0.48f},
               {0.28f, 0.96f},
               {0.0f, 1.0f}},
              6, [](glm::vec3) { return HorsePart::tail; });
  h.add_chart({{0.2f, 0.1f, 0.7f},
               {0.0f, 0.0f, -0.1f},
               {0.0f, -0.1f, 0.0f},
               {0.34f, 0.48f},
               {0.42f, 0.56f},
               {0.0f, 1.0f}},
              4, [](glm::vec3) { return HorsePart::hoof; });
  // Face front, facing +Z: u toward +X... seen from the front the horse's left is on the right.
  h.add_chart({{-0.1f, 1.8f, 1.2f},
               {0.2f, 0.0f, 0.0f},
               {0.0f, -0.5f, 0.0f},
               {0.50f, 0.48f},
               {0.66f, 0.88f},
               {0.0f, 1.0f}},
              10, [](glm::vec3 p) { return p.y > 1.42f ? HorsePart::head : HorsePart::muzzle; });
  // Left cheek, facing +X, with the eye.
  const glm::vec3 eye(0.1f, 1.65f, 1.05f);
  h.add_chart(
      {{0.1f, 1.8f, 1.2f},
       {0.0f, 0.0f, -0.3f},
       {0.0f, -0.4f, 0.0f},
       {0.72f, 0.48f},
       {0.96f, 0.80f},
       {0.3f, 1.0f}},
      12, [eye](glm::vec3 p) { return glm::distance(p, eye) < 0.06f ? HorsePart::eye : HorsePart::head; });
  h.landmarks.eye_left = eye;
  h.landmarks.eye_right = {-0.1f, 1.65f, 1.05f};
  h.landmarks.nostril_left = {0.04f, 1.36f, 1.2f};
  h.landmarks.nostril_right = {-0.04f, 1.36f, 1.2f};
  h.landmarks.forehead = {0.0f, 1.68f, 1.2f};
  h.landmarks.withers_height = 1.5f;
  return h;
}

}  // namespace herd::anim::testing
