#include "herd/anim/skeleton.hpp"

#include <cmath>
#include <string>
#include <unordered_set>

namespace herd::anim {

namespace {

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

bool finite(glm::quat q) {
  return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w);
}

bool finite(const glm::mat4& m) {
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      if (!std::isfinite(m[c][r])) return false;
    }
  }
  return true;
}

}  // namespace

int Skeleton::find_joint(std::string_view name) const {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

Result<Skeleton> build_skeleton(const RawSkeleton& raw) {
  const std::string where = "skeleton '" + raw.name + "'";
  if (raw.joints.empty()) return Error{where + ": joints: none"};
  if (raw.joints.size() > static_cast<std::size_t>(max_joints)) {
    return Error{where + ": joints: " + std::to_string(raw.joints.size()) + " joints, at most " +
                 std::to_string(max_joints) + " supported"};
  }
  Skeleton skeleton;
  skeleton.name_ = raw.name;
  const std::size_t n = raw.joints.size();
  skeleton.names_.reserve(n);
  skeleton.parents_.reserve(n);
  skeleton.rest_.reserve(n);
  skeleton.inverse_binds_.reserve(n);
  std::unordered_set<std::string> seen;
  for (std::size_t i = 0; i < n; ++i) {
    const RawJoint& joint = raw.joints[i];
    const std::string at = where + ": joint " + std::to_string(i) + " '" + joint.name + "'";
    if (joint.name.empty()) return Error{at + ": name: empty"};
    if (!seen.insert(joint.name).second) return Error{at + ": name: used by an earlier joint"};
    if (joint.parent < -1 || joint.parent >= static_cast<int>(i)) {
      return Error{at + ": parent: " + std::to_string(joint.parent) +
                   " is not an earlier joint (joints must be in topological order)"};
    }
    if (!finite(joint.rest.translation)) return Error{at + ": rest translation: not finite"};
    if (!finite(joint.rest.scale)) return Error{at + ": rest scale: not finite"};
    if (!finite(joint.rest.rotation)) return Error{at + ": rest rotation: not finite"};
    const float length = glm::length(joint.rest.rotation);
    if (!(length > 1e-6f)) return Error{at + ": rest rotation: zero quaternion"};
    if (!finite(joint.inverse_bind)) return Error{at + ": inverse bind matrix: not finite"};
    Transform rest = joint.rest;
    rest.rotation = joint.rest.rotation / length;
    skeleton.names_.push_back(joint.name);
    skeleton.parents_.push_back(joint.parent);
    skeleton.rest_.push_back(rest);
    skeleton.inverse_binds_.push_back(joint.inverse_bind);
  }
  return skeleton;
}

}  // namespace herd::anim
