#pragma once
// Test helpers: small hand-made skeletons, and a horse skeleton that follows the team's 48-joint
// contract with plausible proportions (shoulder 1.25 m, elbow 1.0, knee 0.5, fetlock 0.2,
// coronet 0.08; hip 1.35, stifle 1.0, hock 0.55; soles on y = 0), independent of the built-in
// horse so the animation core is tested on its own.

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "herd/anim/model.hpp"

namespace herd::anim::testing {

/// Fills each joint's local rest translation and inverse bind from model-space positions.
inline RawSkeleton skeleton_from_positions(std::string name, const std::vector<std::string>& names,
                                           const std::vector<int>& parents,
                                           const std::vector<glm::vec3>& positions) {
  RawSkeleton skeleton;
  skeleton.name = std::move(name);
  for (std::size_t i = 0; i < names.size(); ++i) {
    RawJoint joint;
    joint.name = names[i];
    joint.parent = parents[i];
    const glm::vec3 above =
        parents[i] < 0 ? glm::vec3(0.0f) : positions[static_cast<std::size_t>(parents[i])];
    joint.rest.translation = positions[i] - above;
    joint.inverse_bind = glm::translate(glm::mat4(1.0f), -positions[i]);
    skeleton.joints.push_back(joint);
  }
  return skeleton;
}

/// A chain root → a → b → c along +Y, one metre per bone, plus a side branch d under a.
inline RawSkeleton chain_skeleton() {
  return skeleton_from_positions("chain", {"root", "a", "b", "c", "d"}, {-1, 0, 1, 2, 1},
                                 {{0, 0, 0}, {0, 1, 0}, {0, 2, 0}, {0, 3, 0}, {1, 1, 0}});
}

/// A 48-joint horse following the team contract (names, order, parents), facing +Z, left +X.
inline RawSkeleton contract_horse_skeleton() {
  std::vector<std::string> names;
  std::vector<int> parents;
  std::vector<glm::vec3> p;
  auto add = [&](const std::string& n, int parent, glm::vec3 position) {
    names.push_back(n);
    parents.push_back(parent);
    p.push_back(position);
  };
  add("root", -1, {0.0f, 0.0f, -0.40f});
  add("pelvis", 0, {0.0f, 1.45f, -0.40f});
  add("spine_1", 1, {0.0f, 1.45f, -0.15f});
  add("spine_2", 2, {0.0f, 1.45f, 0.10f});
  add("spine_3", 3, {0.0f, 1.47f, 0.35f});
  add("chest", 4, {0.0f, 1.45f, 0.55f});
  add("belly", 3, {0.0f, 1.10f, 0.05f});
  add("neck_1", 5, {0.0f, 1.45f, 0.78f});
  add("neck_2", 7, {0.0f, 1.60f, 0.95f});
  add("neck_3", 8, {0.0f, 1.72f, 1.10f});
  add("head", 9, {0.0f, 1.80f, 1.22f});
  add("jaw", 10, {0.0f, 1.60f, 1.28f});
  add("muzzle", 10, {0.0f, 1.42f, 1.48f});
  add("ear_l", 10, {0.06f, 1.88f, 1.20f});
  add("ear_r", 10, {-0.06f, 1.88f, 1.20f});
  add("forelock", 10, {0.0f, 1.86f, 1.26f});
  add("mane_1", 7, {0.0f, 1.60f, 0.78f});
  add("mane_2", 8, {0.0f, 1.75f, 0.97f});
  for (const char* side : {"l", "r"}) {
    const float x = side[0] == 'l' ? 0.18f : -0.18f;
    const int first = static_cast<int>(names.size());
    const std::string s = std::string("_f") + side;
    add("scapula" + s, 5, {x * 0.8f, 1.50f, 0.55f});
    add("humerus" + s, first, {x, 1.25f, 0.75f});
    add("forearm" + s, first + 1, {x, 1.00f, 0.58f});
    add("cannon" + s, first + 2, {x, 0.50f, 0.60f});
    add("pastern" + s, first + 3, {x, 0.20f, 0.60f});
    add("hoof" + s, first + 4, {x, 0.08f, 0.66f});
  }
  for (const char* side : {"l", "r"}) {
    const float x = side[0] == 'l' ? 0.19f : -0.19f;
    const int first = static_cast<int>(names.size());
    const std::string s = std::string("_h") + side;
    add("femur" + s, 1, {x, 1.35f, -0.55f});
    add("tibia" + s, first, {x, 1.00f, -0.38f});
    add("cannon" + s, first + 1, {x, 0.55f, -0.70f});
    add("pastern" + s, first + 2, {x, 0.20f, -0.68f});
    add("hoof" + s, first + 3, {x, 0.08f, -0.62f});
  }
  for (int i = 0; i < 8; ++i) {
    add("tail_" + std::to_string(i + 1), i == 0 ? 1 : static_cast<int>(names.size()) - 1,
        {0.0f, 1.40f - 0.09f * static_cast<float>(i), -0.52f - 0.08f * static_cast<float>(i)});
  }
  return skeleton_from_positions("contract_horse", names, parents, p);
}

}  // namespace herd::anim::testing

namespace herd::anim::testing {

/// Points on each hoof (in the order hoof_fl, hoof_fr, hoof_hl, hoof_hr) given in the hoof
/// joint's frame: the sole centre is the ground point straight below the hoof joint at rest.
struct HoofPoints {
  std::array<int, 4> joint{};
  std::array<glm::vec4, 4> sole{};  ///< hoof-local sole centre
};

/// A joint's index by name (-1 when absent) and its bind position: the contract's rest rotations
/// are identities and its scales 1, so the position is the sum of the translations above it.
struct BindJoint {
  int index = -1;
  glm::vec3 position{0.0f};
};

inline BindJoint bind_joint(const RawSkeleton& skeleton, std::string_view name) {
  BindJoint out;
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    if (skeleton.joints[j].name == name) out.index = static_cast<int>(j);
  }
  for (int j = out.index; j >= 0; j = skeleton.joints[static_cast<std::size_t>(j)].parent) {
    out.position += skeleton.joints[static_cast<std::size_t>(j)].rest.translation;
  }
  return out;
}

inline HoofPoints hoof_points(const RawSkeleton& skeleton) {
  HoofPoints points;
  const std::array<const char*, 4> names = {"hoof_fl", "hoof_fr", "hoof_hl", "hoof_hr"};
  for (std::size_t h = 0; h < 4; ++h) {
    const auto [index, position] = bind_joint(skeleton, names[h]);
    points.joint[h] = index;
    points.sole[h] = glm::vec4(0.0f, -position.y, 0.0f, 1.0f);
  }
  return points;
}

}  // namespace herd::anim::testing
