#pragma once
// Skeleton modifiers (seed 5.1.2): simple bone transforms recorded in order and applied in order
// to a rest pose, giving one horse its own shape.

#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"
#include "herd/anim/skeleton.hpp"

namespace herd::anim {

/// What one recorded operation does.
enum class BoneOp : std::uint8_t { scale, translate, rotate };

/// One recorded operation.
struct BoneOperation {
  BoneOp op = BoneOp::scale;
  std::string bone;
  glm::vec3 value{1.0f};                        ///< scale factors or position
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  ///< for rotate
  bool scale_children = true;                   ///< for scale
};

/// A list of bone operations applied in order to a rest pose.
///
/// - scale_bone multiplies the bone's local scale by `scale` (per axis). With scale_children =
///   true the whole branch below grows with it: children move with the scaled bone's far end and
///   are scaled too (a longer leg). With false only the bone's own part changes (a thicker leg,
///   a rounder belly): each child's local translation and scale are divided by `scale`, so the
///   children keep their model-space positions, sizes and bone lengths (exact when the child's
///   rest rotation is identity or the scale is uniform, as in the horse's rig). Under animation
///   the children turn inside the scaled frame, so a non-uniform scale stays exact only along
///   the axis they turn about (x for the horse's legs, which swing about x).
/// - translate_bone sets the bone's local translation (the offset from its parent) to
///   `position`; its children follow it.
/// - rotate_bone turns the bone in its own frame: local rotation ← local rotation · rotation.
///   The vector form takes per-axis angles in radians, applied X, then Y, then Z in the bone's
///   frame (rotation = Rx · Ry · Rz).
class SkeletonModifier {
 public:
  /// Records a scale; returns *this for chaining.
  SkeletonModifier& scale_bone(std::string name, glm::vec3 scale, bool scale_children = true);
  /// Records a translation to `position` (local to the parent).
  SkeletonModifier& translate_bone(std::string name, glm::vec3 position);
  /// Records a rotation by per-axis angles in radians (Rx · Ry · Rz).
  SkeletonModifier& rotate_bone(std::string name, glm::vec3 angles);
  /// Records a rotation by a quaternion.
  SkeletonModifier& rotate_bone(std::string name, glm::quat rotation);

  /// The operations in the order recorded.
  [[nodiscard]] std::span<const BoneOperation> operations() const { return ops_; }

  /// Applies the operations in order to `pose` (a rest pose of `skeleton`, one entry per joint),
  /// in place. An unknown bone name is an Error naming the bone and the skeleton; operations
  /// before it have been applied then.
  [[nodiscard]] Status apply(const Skeleton& skeleton, std::span<Transform> pose) const;

  /// The skeleton's rest pose with the operations applied.
  [[nodiscard]] Result<std::vector<Transform>> apply(const Skeleton& skeleton) const;

 private:
  std::vector<BoneOperation> ops_;
};

}  // namespace herd::anim
