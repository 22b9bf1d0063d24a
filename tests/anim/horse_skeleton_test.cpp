// The built-in horse's skeleton against the team's fixed 48-joint contract.
#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "herd/anim/horse.hpp"

namespace herd::anim {
namespace {

struct ContractJoint {
  const char* name;
  int parent;
};

// Written out from the contract, independently of the builder's own table.
constexpr std::array<ContractJoint, 48> contract = {{
    {"root", -1},       {"pelvis", 0},      {"spine_1", 1},     {"spine_2", 2},     {"spine_3", 3},
    {"chest", 4},       {"belly", 3},       {"neck_1", 5},      {"neck_2", 7},      {"neck_3", 8},
    {"head", 9},        {"jaw", 10},        {"muzzle", 10},     {"ear_l", 10},      {"ear_r", 10},
    {"forelock", 10},   {"mane_1", 7},      {"mane_2", 8},      {"scapula_fl", 5},  {"humerus_fl", 18},
    {"forearm_fl", 19}, {"cannon_fl", 20},  {"pastern_fl", 21}, {"hoof_fl", 22},    {"scapula_fr", 5},
    {"humerus_fr", 24}, {"forearm_fr", 25}, {"cannon_fr", 26},  {"pastern_fr", 27}, {"hoof_fr", 28},
    {"femur_hl", 1},    {"tibia_hl", 30},   {"cannon_hl", 31},  {"pastern_hl", 32}, {"hoof_hl", 33},
    {"femur_hr", 1},    {"tibia_hr", 35},   {"cannon_hr", 36},  {"pastern_hr", 37}, {"hoof_hr", 38},
    {"tail_1", 1},      {"tail_2", 40},     {"tail_3", 41},     {"tail_4", 42},     {"tail_5", 43},
    {"tail_6", 44},     {"tail_7", 45},     {"tail_8", 46},
}};

std::vector<glm::vec3> model_positions(const RawSkeleton& skeleton) {
  std::vector<glm::vec3> p(skeleton.joints.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const RawJoint& j = skeleton.joints[i];
    p[i] = j.rest.translation + (j.parent < 0 ? glm::vec3(0.0f) : p[static_cast<std::size_t>(j.parent)]);
  }
  return p;
}

int find(const RawSkeleton& s, const std::string& name) {
  for (std::size_t i = 0; i < s.joints.size(); ++i)
    if (s.joints[i].name == name) return static_cast<int>(i);
  return -1;
}

TEST(HorseSkeleton, FollowsTheContractNamesOrderAndParents) {
  const RawSkeleton s = build_horse_skeleton();
  ASSERT_EQ(s.joints.size(), contract.size());
  for (std::size_t i = 0; i < contract.size(); ++i) {
    EXPECT_EQ(s.joints[i].name, contract[i].name) << "joint " << i;
    EXPECT_EQ(s.joints[i].parent, contract[i].parent) << contract[i].name;
  }
}

TEST(HorseSkeleton, RestRotationsAreIdentityAndInverseBindsUndoModelPositions) {
  const RawSkeleton s = build_horse_skeleton();
  const std::vector<glm::vec3> p = model_positions(s);
  for (std::size_t i = 0; i < s.joints.size(); ++i) {
    const RawJoint& j = s.joints[i];
    EXPECT_EQ(j.rest.rotation, glm::quat(1.0f, 0.0f, 0.0f, 0.0f)) << j.name;
    EXPECT_EQ(j.rest.scale, glm::vec3(1.0f)) << j.name;
    const glm::mat4 expected = glm::translate(glm::mat4(1.0f), -p[i]);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) EXPECT_NEAR(j.inverse_bind[c][r], expected[c][r], 1e-5f) << j.name;
  }
}

TEST(HorseSkeleton, HasAHorsesProportionsFacingPlusZWithLeftOnPlusX) {
  const RawSkeleton s = build_horse_skeleton();
  const std::vector<glm::vec3> p = model_positions(s);
  auto at = [&](const char* name) {
    const int i = find(s, name);
    EXPECT_GE(i, 0) << name;
    return i < 0 ? glm::vec3(0.0f) : p[static_cast<std::size_t>(i)];
  };
  EXPECT_EQ(at("root").y, 0.0f);
  for (const char* side : {"l", "r"}) {
    const std::string f = std::string("_f") + side;
    const std::string h = std::string("_h") + side;
    // Front leg: shoulder above elbow above knee above fetlock above coronet.
    EXPECT_GT(at(("humerus" + f).c_str()).y, at(("forearm" + f).c_str()).y);
    EXPECT_GT(at(("forearm" + f).c_str()).y, at(("cannon" + f).c_str()).y);
    EXPECT_GT(at(("cannon" + f).c_str()).y, at(("pastern" + f).c_str()).y);
    EXPECT_GT(at(("pastern" + f).c_str()).y, at(("hoof" + f).c_str()).y);
    EXPECT_NEAR(at(("forearm" + f).c_str()).y, 1.0f, 0.1f) << "elbow height";
    EXPECT_NEAR(at(("cannon" + f).c_str()).y, 0.5f, 0.06f) << "knee height";
    // Hind leg: hip above stifle above hock above fetlock above coronet.
    EXPECT_GT(at(("femur" + h).c_str()).y, at(("tibia" + h).c_str()).y);
    EXPECT_GT(at(("tibia" + h).c_str()).y, at(("cannon" + h).c_str()).y);
    EXPECT_GT(at(("cannon" + h).c_str()).y, at(("pastern" + h).c_str()).y);
    EXPECT_GT(at(("pastern" + h).c_str()).y, at(("hoof" + h).c_str()).y);
    EXPECT_NEAR(at(("cannon" + h).c_str()).y, 0.56f, 0.06f) << "hock height";
    // Hoof joints sit at the top of the hoof.
    EXPECT_GT(at(("hoof" + f).c_str()).y, 0.05f);
    EXPECT_LT(at(("hoof" + f).c_str()).y, 0.12f);
    EXPECT_GT(at(("hoof" + h).c_str()).y, 0.05f);
    EXPECT_LT(at(("hoof" + h).c_str()).y, 0.12f);
    // Front legs ahead of the hind legs.
    EXPECT_GT(at(("hoof" + f).c_str()).z, at(("hoof" + h).c_str()).z + 1.0f);
    const float sign = side[0] == 'l' ? 1.0f : -1.0f;
    EXPECT_GT(sign * at(("hoof" + f).c_str()).x, 0.1f);
    EXPECT_GT(sign * at(("hoof" + h).c_str()).x, 0.1f);
  }
  EXPECT_GT(at("ear_l").x, 0.0f);
  EXPECT_LT(at("ear_r").x, 0.0f);
  EXPECT_GT(at("muzzle").z, at("chest").z);
  EXPECT_LT(at("tail_8").z, at("pelvis").z);
  EXPECT_LT(at("tail_8").y, at("tail_1").y);
}

TEST(HorseSkeleton, MatchesTheBodysSkeleton) {
  const RawSkeleton alone = build_horse_skeleton();
  const RawSkeleton with_body = build_horse_body().skeleton;
  ASSERT_EQ(alone.joints.size(), with_body.joints.size());
  for (std::size_t i = 0; i < alone.joints.size(); ++i) {
    EXPECT_EQ(alone.joints[i].name, with_body.joints[i].name);
    EXPECT_EQ(alone.joints[i].rest.translation, with_body.joints[i].rest.translation);
  }
}

}  // namespace
}  // namespace herd::anim
