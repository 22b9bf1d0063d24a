#include "herd/anim/local_to_model_job.hpp"

#include <glm/gtc/quaternion.hpp>

namespace herd::anim {

glm::mat4 to_matrix(const Transform& transform) {
  const glm::mat3 r = glm::mat3_cast(transform.rotation);
  glm::mat4 m(1.0f);
  m[0] = glm::vec4(r[0] * transform.scale.x, 0.0f);
  m[1] = glm::vec4(r[1] * transform.scale.y, 0.0f);
  m[2] = glm::vec4(r[2] * transform.scale.z, 0.0f);
  m[3] = glm::vec4(transform.translation, 1.0f);
  return m;
}

bool LocalToModelJob::validate() const {
  if (local.size() != parents.size() || output.size() != parents.size()) return false;
  for (std::size_t i = 0; i < parents.size(); ++i) {
    if (parents[i] < -1 || parents[i] >= static_cast<int>(i)) return false;
  }
  return true;
}

bool LocalToModelJob::run() const {
  if (!validate()) return false;
  for (std::size_t i = 0; i < parents.size(); ++i) {
    const int parent = parents[i];
    const glm::mat4& above = parent < 0 ? root : output[static_cast<std::size_t>(parent)];
    output[i] = above * to_matrix(local[i]);
  }
  return true;
}

}  // namespace herd::anim
