#include "herd/anim/skeleton.hpp"

#include <gtest/gtest.h>

#include "contract_skeleton.hpp"

namespace herd::anim {
namespace {

TEST(Skeleton, BuildsNamesParentsRestAndInverseBinds) {
  RawSkeleton raw = testing::chain_skeleton();
  raw.joints[2].rest.rotation = glm::quat(2.0f, 0.0f, 0.0f, 0.0f);  // not unit: gets normalised
  const Result<Skeleton> skeleton = build_skeleton(raw);
  ASSERT_TRUE(skeleton) << skeleton.error().message;
  EXPECT_EQ(skeleton->name(), "chain");
  ASSERT_EQ(skeleton->num_joints(), 5);
  EXPECT_EQ(skeleton->joint_names()[3], "c");
  EXPECT_EQ(skeleton->parents()[4], 1);
  EXPECT_EQ(skeleton->rest_pose()[1].translation, glm::vec3(0.0f, 1.0f, 0.0f));
  EXPECT_FLOAT_EQ(skeleton->rest_pose()[2].rotation.w, 1.0f);
  EXPECT_EQ(skeleton->inverse_binds()[3][3], glm::vec4(0.0f, -3.0f, 0.0f, 1.0f));
  EXPECT_EQ(skeleton->find_joint("d"), 4);
  EXPECT_EQ(skeleton->find_joint("root"), 0);
  EXPECT_EQ(skeleton->find_joint("missing"), -1);
}

TEST(Skeleton, ContractHorseHas48Joints) {
  const Result<Skeleton> skeleton = build_skeleton(testing::contract_horse_skeleton());
  ASSERT_TRUE(skeleton) << skeleton.error().message;
  EXPECT_EQ(skeleton->num_joints(), 48);
  EXPECT_EQ(skeleton->find_joint("hoof_fl"), 23);
  EXPECT_EQ(skeleton->find_joint("hoof_hr"), 39);
  EXPECT_EQ(skeleton->find_joint("tail_8"), 47);
}

void expect_error(const RawSkeleton& raw, const std::string& fragment) {
  const Result<Skeleton> skeleton = build_skeleton(raw);
  ASSERT_FALSE(skeleton);
  EXPECT_NE(skeleton.error().message.find(fragment), std::string::npos) << skeleton.error().message;
  EXPECT_NE(skeleton.error().message.find("skeleton '" + raw.name + "'"), std::string::npos);
}

TEST(Skeleton, RejectsBadData) {
  expect_error(RawSkeleton{"empty", {}}, "joints: none");
  RawSkeleton raw = testing::chain_skeleton();
  raw.joints[3].name = "a";
  expect_error(raw, "joint 3 'a': name: used by an earlier joint");
  raw = testing::chain_skeleton();
  raw.joints[2].name.clear();
  expect_error(raw, "joint 2 '': name: empty");
  raw = testing::chain_skeleton();
  raw.joints[1].parent = 3;
  expect_error(raw, "joint 1 'a': parent: 3 is not an earlier joint");
  raw = testing::chain_skeleton();
  raw.joints[1].parent = 1;
  expect_error(raw, "parent: 1 is not an earlier joint");
  raw = testing::chain_skeleton();
  raw.joints[0].parent = -2;
  expect_error(raw, "parent: -2");
  raw = testing::chain_skeleton();
  raw.joints[2].rest.translation.y = std::numeric_limits<float>::quiet_NaN();
  expect_error(raw, "joint 2 'b': rest translation: not finite");
  raw = testing::chain_skeleton();
  raw.joints[2].rest.scale.x = std::numeric_limits<float>::infinity();
  expect_error(raw, "rest scale: not finite");
  raw = testing::chain_skeleton();
  raw.joints[2].rest.rotation = glm::quat(0.0f, 0.0f, 0.0f, 0.0f);
  expect_error(raw, "rest rotation: zero quaternion");
  raw = testing::chain_skeleton();
  raw.joints[4].inverse_bind[1][2] = std::numeric_limits<float>::quiet_NaN();
  expect_error(raw, "joint 4 'd': inverse bind matrix: not finite");
}

}  // namespace
}  // namespace herd::anim
