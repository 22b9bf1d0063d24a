#pragma once
// Transform helpers shared by the glTF reader and writer (private to herd::anim).

#include <cmath>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "herd/anim/model.hpp"

namespace herd::anim::gltf_internal {

/// T·R·S as one matrix.
inline glm::mat4 trs_matrix(const Transform& t) {
  glm::mat4 m = glm::mat4_cast(t.rotation);
  m[0] *= t.scale.x;
  m[1] *= t.scale.y;
  m[2] *= t.scale.z;
  m[3] = glm::vec4(t.translation, 1.0f);
  return m;
}

/// A matrix split into T, R, S; exact is false when the matrix had shear (dropped).
struct Decomposed {
  Transform transform;
  bool exact = true;
};

inline Decomposed decompose(const glm::mat4& m) {
  Decomposed out;
  out.transform.translation = glm::vec3(m[3]);
  glm::vec3 columns[3] = {glm::vec3(m[0]), glm::vec3(m[1]), glm::vec3(m[2])};
  glm::vec3 scale(glm::length(columns[0]), glm::length(columns[1]), glm::length(columns[2]));
  if (glm::determinant(glm::mat3(m)) < 0.0f) scale.x = -scale.x;  // a mirror goes into one scale
  for (int i = 0; i < 3; ++i) {
    if (scale[i] == 0.0f) {
      out.exact = false;
      out.transform.scale = scale;
      return out;  // degenerate: keep translation and scale, identity rotation
    }
    columns[i] /= scale[i];
  }
  const float shear = std::abs(glm::dot(columns[0], columns[1])) +
                      std::abs(glm::dot(columns[0], columns[2])) + std::abs(glm::dot(columns[1], columns[2]));
  out.exact = shear < 1e-4f;
  out.transform.scale = scale;
  out.transform.rotation = glm::normalize(glm::quat_cast(glm::mat3(columns[0], columns[1], columns[2])));
  return out;
}

}  // namespace herd::anim::gltf_internal
