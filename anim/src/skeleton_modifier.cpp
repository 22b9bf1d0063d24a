#include "herd/anim/skeleton_modifier.hpp"

#include <utility>

namespace herd::anim {

namespace {

const char* op_name(BoneOp op) {
  switch (op) {
    case BoneOp::scale:
      return "scale_bone";
    case BoneOp::translate:
      return "translate_bone";
    case BoneOp::rotate:
      return "rotate_bone";
  }
  return "unknown";
}

}  // namespace

SkeletonModifier& SkeletonModifier::scale_bone(std::string name, glm::vec3 scale, bool scale_children) {
  BoneOperation op;
  op.op = BoneOp::scale;
  op.bone = std::move(name);
  op.value = scale;
  op.scale_children = scale_children;
  ops_.push_back(std::move(op));
  return *this;
}

SkeletonModifier& SkeletonModifier::translate_bone(std::string name, glm::vec3 position) {
  BoneOperation op;
  op.op = BoneOp::translate;
  op.bone = std::move(name);
  op.value = position;
  ops_.push_back(std::move(op));
  return *this;
}

SkeletonModifier& SkeletonModifier::rotate_bone(std::string name, glm::vec3 angles) {
  const glm::quat qx = glm::angleAxis(angles.x, glm::vec3(1.0f, 0.0f, 0.0f));
  const glm::quat qy = glm::angleAxis(angles.y, glm::vec3(0.0f, 1.0f, 0.0f));
  const glm::quat qz = glm::angleAxis(angles.z, glm::vec3(0.0f, 0.0f, 1.0f));
  return rotate_bone(std::move(name), qx * qy * qz);
}

SkeletonModifier& SkeletonModifier::rotate_bone(std::string name, glm::quat rotation) {
  BoneOperation op;
  op.op = BoneOp::rotate;
  op.bone = std::move(name);
  op.rotation = glm::normalize(rotation);
  ops_.push_back(std::move(op));
  return *this;
}

Status SkeletonModifier::apply(const Skeleton& skeleton, std::span<Transform> pose) const {
  const std::string where = "skeleton '" + skeleton.name() + "'";
  if (pose.size() != static_cast<std::size_t>(skeleton.num_joints())) {
    return Error{where + ": pose: " + std::to_string(pose.size()) + " transforms for " +
                 std::to_string(skeleton.num_joints()) + " joints"};
  }
  const std::span<const int> parents = skeleton.parents();
  for (const BoneOperation& op : ops_) {
    const int joint = skeleton.find_joint(op.bone);
    if (joint < 0) return Error{where + ": " + op_name(op.op) + ": no bone named '" + op.bone + "'"};
    Transform& bone = pose[static_cast<std::size_t>(joint)];
    switch (op.op) {
      case BoneOp::scale:
        if (!op.scale_children && (op.value.x == 0.0f || op.value.y == 0.0f || op.value.z == 0.0f)) {
          return Error{where + ": scale_bone: bone '" + op.bone +
                       "': a zero scale cannot keep the children's size (scale_children = false)"};
        }
        bone.scale *= op.value;
        if (!op.scale_children) {
          // Children come after their parent, so only later joints can be children.
          for (std::size_t c = static_cast<std::size_t>(joint) + 1; c < parents.size(); ++c) {
            if (parents[c] == joint) {
              pose[c].translation /= op.value;
              pose[c].scale /= op.value;
            }
          }
        }
        break;
      case BoneOp::translate:
        bone.translation = op.value;
        break;
      case BoneOp::rotate:
        bone.rotation = glm::normalize(bone.rotation * op.rotation);
        break;
    }
  }
  return Ok{};
}

Result<std::vector<Transform>> SkeletonModifier::apply(const Skeleton& skeleton) const {
  std::vector<Transform> pose(skeleton.rest_pose().begin(), skeleton.rest_pose().end());
  Status status = apply(skeleton, pose);
  if (!status) return status.error();
  return pose;
}

}  // namespace herd::anim
