#pragma once
// Runtime skeleton: immutable, built once from a RawSkeleton, read by the per-frame jobs.
// Joints are stored structure-of-arrays (names, parents, rest pose, inverse binds), in
// topological order (every parent before its children).

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"

namespace herd::anim {

/// Most joints a skeleton may have (glTF skins index joints with 16-bit values).
inline constexpr int max_joints = 65535;

/// An immutable skeleton: named joints, parents, rest pose and inverse bind matrices.
class Skeleton {
 public:
  Skeleton() = default;

  /// The skeleton's name (used in error messages).
  [[nodiscard]] const std::string& name() const { return name_; }
  /// Number of joints.
  [[nodiscard]] int num_joints() const { return static_cast<int>(parents_.size()); }
  /// Joint names, unique.
  [[nodiscard]] std::span<const std::string> joint_names() const { return names_; }
  /// Parent index of each joint, -1 for a root; always smaller than the joint's own index.
  [[nodiscard]] std::span<const int> parents() const { return parents_; }
  /// Rest (bind) pose, local to each parent; rotations normalised.
  [[nodiscard]] std::span<const Transform> rest_pose() const { return rest_; }
  /// Model space → joint space at bind time, one per joint.
  [[nodiscard]] std::span<const glm::mat4> inverse_binds() const { return inverse_binds_; }
  /// Index of the joint called `name`, or -1.
  [[nodiscard]] int find_joint(std::string_view name) const;

 private:
  friend Result<Skeleton> build_skeleton(const RawSkeleton& raw);
  std::string name_;
  std::vector<std::string> names_;
  std::vector<int> parents_;
  std::vector<Transform> rest_;
  std::vector<glm::mat4> inverse_binds_;
};

/// Validates `raw` (at least one joint, parents before children, unique non-empty names, finite
/// rest pose with non-zero rotations, finite inverse binds) and builds the runtime skeleton.
Result<Skeleton> build_skeleton(const RawSkeleton& raw);

}  // namespace herd::anim
