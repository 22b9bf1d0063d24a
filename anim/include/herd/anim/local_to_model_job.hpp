#pragma once
// Local-to-model: a local pose and the skeleton's parents → model-space joint matrices.

#include <span>

#include <glm/glm.hpp>

#include "herd/anim/model.hpp"

namespace herd::anim {

/// Converts a local pose to model-space matrices: model[i] = root · model[parent[i]] · TRS(local[i]).
/// Parents must come before children (as in a Skeleton). Owns nothing; allocates nothing.
struct LocalToModelJob {
  std::span<const int> parents;        ///< Skeleton::parents()
  std::span<const Transform> local;    ///< one per joint
  glm::mat4 root{1.0f};                ///< applied above the joints without a parent
  std::span<glm::mat4> output;         ///< one per joint

  /// True when local and output have one entry per parent and every parent index is -1 or
  /// smaller than its joint's.
  [[nodiscard]] bool validate() const;
  /// Computes the matrices; returns false (writing nothing) when validate() fails.
  bool run() const;
};

/// The matrix T·R·S of a local transform.
glm::mat4 to_matrix(const Transform& transform);

}  // namespace herd::anim
