#include "herd/anim/skeleton_modifier.hpp"

#include <vector>

#include <gtest/gtest.h>

#include "contract_skeleton.hpp"
#include "herd/anim/local_to_model_job.hpp"

namespace herd::anim {
namespace {

void expect_vec(glm::vec3 actual, glm::vec3 expected) {
  EXPECT_NEAR(actual.x, expected.x, 1e-5f);
  EXPECT_NEAR(actual.y, expected.y, 1e-5f);
  EXPECT_NEAR(actual.z, expected.z, 1e-5f);
}

struct Shaped {
  std::vector<Transform> pose;
  std::vector<glm::mat4> model;
  glm::vec3 position(int joint) const { return glm::vec3(model[static_cast<std::size_t>(joint)][3]); }
  // Model-space size of a joint's frame along each of its axes.
  glm::vec3 size(int joint) const {
    const glm::mat4& m = model[static_cast<std::size_t>(joint)];
    return {glm::length(glm::vec3(m[0])), glm::length(glm::vec3(m[1])), glm::length(glm::vec3(m[2]))};
  }
};

const Skeleton& chain() {
  static const Skeleton skeleton = build_skeleton(testing::chain_skeleton()).value();
  return skeleton;
}

Shaped shape(const SkeletonModifier& modifier, const Skeleton& skeleton = chain()) {
  Result<std::vector<Transform>> pose = modifier.apply(skeleton);
  EXPECT_TRUE(pose) << pose.error().message;
  Shaped s{std::move(pose).value(), std::vector<glm::mat4>(static_cast<std::size_t>(skeleton.num_joints()))};
  LocalToModelJob job{skeleton.parents(), s.pose, glm::mat4(1.0f), s.model};
  EXPECT_TRUE(job.run());
  return s;
}

// Chain: root (0,0,0) → a (0,1,0) → b (0,2,0) → c (0,3,0); d (1,1,0) under a.

TEST(SkeletonModifier, RecordsOperationsInOrder) {
  SkeletonModifier m;
  m.scale_bone("a", glm::vec3(2.0f), false).translate_bone("b", {1, 2, 3}).rotate_bone("c", glm::vec3(0.5f));
  ASSERT_EQ(m.operations().size(), 3u);
  EXPECT_EQ(m.operations()[0].op, BoneOp::scale);
  EXPECT_FALSE(m.operations()[0].scale_children);
  EXPECT_EQ(m.operations()[1].bone, "b");
  EXPECT_EQ(m.operations()[2].op, BoneOp::rotate);
}

TEST(SkeletonModifier, ScaleWithChildrenScalesTheWholeBranch) {
  SkeletonModifier m;
  m.scale_bone("b", {1.0f, 1.5f, 1.0f}, true);
  const Shaped s = shape(m);
  expect_vec(s.position(2), {0, 2, 0});    // the scaled bone starts where it did
  expect_vec(s.position(3), {0, 3.5f, 0});  // its end moved: the bone is 1.5 m long
  expect_vec(s.size(2), {1.0f, 1.5f, 1.0f});
  expect_vec(s.size(3), {1.0f, 1.5f, 1.0f});  // the child is scaled too
  expect_vec(s.position(4), {1, 1, 0});     // other branches untouched
}

TEST(SkeletonModifier, ScaleWithoutChildrenKeepsTheirPlaceSizeAndLengths) {
  SkeletonModifier m;
  m.scale_bone("a", {2.0f, 1.5f, 3.0f}, false);
  const Shaped s = shape(m);
  expect_vec(s.size(1), {2.0f, 1.5f, 3.0f});
  // Only a's own part changed: b and d stay where they were, with their size, and b keeps its
  // length to c.
  expect_vec(s.position(2), {0, 2, 0});
  expect_vec(s.position(4), {1, 1, 0});
  expect_vec(s.position(3), {0, 3, 0});
  expect_vec(s.size(2), {1, 1, 1});
  expect_vec(s.size(4), {1, 1, 1});
  expect_vec(s.size(3), {1, 1, 1});
  // The same scale with children moves and scales them.
  SkeletonModifier with;
  with.scale_bone("a", {2.0f, 1.5f, 3.0f}, true);
  const Shaped w = shape(with);
  expect_vec(w.position(2), {0, 2.5f, 0});
  expect_vec(w.position(4), {2, 1, 0});
  expect_vec(w.size(2), {2.0f, 1.5f, 3.0f});
  EXPECT_NEAR(glm::distance(w.position(2), w.position(3)), 1.5f, 1e-5f);
}

TEST(SkeletonModifier, ScaleWithoutChildrenUnderARotatedParent) {
  // The compensation works in the scaled bone's own axes, whatever its orientation.
  SkeletonModifier m;
  m.rotate_bone("a", glm::vec3(0.0f, 0.0f, glm::radians(30.0f))).scale_bone("a", {1.0f, 2.0f, 1.0f}, false);
  SkeletonModifier turned;
  turned.rotate_bone("a", glm::vec3(0.0f, 0.0f, glm::radians(30.0f)));
  const Shaped s = shape(m);
  const Shaped t = shape(turned);
  for (int j : {2, 3, 4}) {
    expect_vec(s.position(j), t.position(j));
    expect_vec(s.size(j), {1, 1, 1});
  }
  expect_vec(s.size(1), {1, 2, 1});
}

TEST(SkeletonModifier, ScaleComposesWithTheRestScale) {
  SkeletonModifier m;
  m.scale_bone("c", glm::vec3(2.0f)).scale_bone("c", glm::vec3(1.5f, 1.0f, 1.0f));
  expect_vec(shape(m).pose[3].scale, {3.0f, 2.0f, 2.0f});
}

TEST(SkeletonModifier, TranslateMovesTheBoneAndItsChildren) {
  SkeletonModifier m;
  m.translate_bone("b", {0.5f, 2.0f, 0.0f});
  const Shaped s = shape(m);
  expect_vec(s.pose[2].translation, {0.5f, 2.0f, 0.0f});
  expect_vec(s.position(2), {0.5f, 3.0f, 0.0f});
  expect_vec(s.position(3), {0.5f, 4.0f, 0.0f});
}

TEST(SkeletonModifier, RotateTurnsTheBoneInItsFrame) {
  SkeletonModifier m;
  m.rotate_bone("b", glm::vec3(0.0f, 0.0f, glm::radians(90.0f)));
  const Shaped s = shape(m);
  expect_vec(s.position(2), {0, 2, 0});
  expect_vec(s.position(3), {-1, 2, 0});
}

TEST(SkeletonModifier, PerAxisAnglesApplyXThenYThenZ) {
  // Rx·Ry·Rz on the child offset (0, 1, 0): Rz(90°) → (-1, 0, 0); Ry(90°) → (0, 0, 1);
  // Rx(90°) → (0, -1, 0).
  SkeletonModifier m;
  m.rotate_bone("b", glm::radians(glm::vec3(90.0f, 90.0f, 90.0f)));
  expect_vec(shape(m).position(3), glm::vec3(0, 2, 0) + glm::vec3(0, -1, 0));
}

TEST(SkeletonModifier, OrderMatters) {
  const float q = glm::radians(90.0f);
  SkeletonModifier xy;
  xy.rotate_bone("b", glm::vec3(q, 0, 0)).rotate_bone("b", glm::vec3(0, 0, q));
  SkeletonModifier yx;
  yx.rotate_bone("b", glm::vec3(0, 0, q)).rotate_bone("b", glm::vec3(q, 0, 0));
  // Rx·Rz (0,1,0) = Rx (-1,0,0) = (-1,0,0); Rz·Rx (0,1,0) = Rz (0,0,1) = (0,0,1).
  expect_vec(shape(xy).position(3), {-1, 2, 0});
  expect_vec(shape(yx).position(3), {0, 2, 1});
  // A translation after a scale of the same parent lands in the scaled frame either way, but a
  // second translation of the same bone wins.
  SkeletonModifier t1;
  t1.translate_bone("c", {0, 2, 0}).translate_bone("c", {0, 3, 0});
  SkeletonModifier t2;
  t2.translate_bone("c", {0, 3, 0}).translate_bone("c", {0, 2, 0});
  expect_vec(shape(t1).position(3), {0, 5, 0});
  expect_vec(shape(t2).position(3), {0, 4, 0});
  // A child translated after its parent's scale (children kept) lands in the scaled frame; one
  // translated before keeps its place.
  SkeletonModifier st;
  st.scale_bone("a", {1, 2, 1}, false).translate_bone("b", {0, 1, 0});
  SkeletonModifier ts;
  ts.translate_bone("b", {0, 1, 0}).scale_bone("a", {1, 2, 1}, false);
  expect_vec(shape(st).position(2), {0, 3, 0});
  expect_vec(shape(ts).position(2), {0, 2, 0});
}

TEST(SkeletonModifier, UnknownBoneNamesTheBoneAndTheSkeleton) {
  SkeletonModifier m;
  m.scale_bone("a", glm::vec3(2.0f)).rotate_bone("wing", glm::vec3(1.0f));
  const Result<std::vector<Transform>> pose = m.apply(chain());
  ASSERT_FALSE(pose);
  EXPECT_EQ(pose.error().message, "skeleton 'chain': rotate_bone: no bone named 'wing'");
  std::vector<Transform> wrong(3);
  EXPECT_FALSE(m.apply(chain(), wrong));
}

TEST(SkeletonModifier, ZeroScaleCannotKeepChildren) {
  SkeletonModifier m;
  m.scale_bone("a", {0.0f, 1.0f, 1.0f}, false);
  const Result<std::vector<Transform>> pose = m.apply(chain());
  ASSERT_FALSE(pose);
  EXPECT_NE(pose.error().message.find("bone 'a'"), std::string::npos);
}

TEST(SkeletonModifier, HorseTailLengthAndThickerLegs) {
  const Skeleton horse = build_skeleton(testing::contract_horse_skeleton()).value();
  const Shaped before = shape(SkeletonModifier{}, horse);
  // Tail length: the dock's first bone scaled along z with its children stretches the tail.
  SkeletonModifier tail;
  tail.scale_bone("tail_1", {1.0f, 1.0f, 1.2f}, true);
  const Shaped longer = shape(tail, horse);
  const int t1 = horse.find_joint("tail_1");
  const int t8 = horse.find_joint("tail_8");
  const glm::vec3 d_before = before.position(t8) - before.position(t1);
  const glm::vec3 d_after = longer.position(t8) - longer.position(t1);
  EXPECT_NEAR(d_after.z, 1.2f * d_before.z, 1e-5f);
  EXPECT_NEAR(d_after.y, d_before.y, 1e-5f);
  // Thicker legs: the upper leg bones widen, the joints below stay put.
  SkeletonModifier weight;
  weight.scale_bone("humerus_fl", {1.2f, 1.0f, 1.2f}, false);
  const Shaped thick = shape(weight, horse);
  for (const char* joint : {"forearm_fl", "cannon_fl", "hoof_fl"}) {
    const int j = horse.find_joint(joint);
    expect_vec(thick.position(j), before.position(j));
    expect_vec(thick.size(j), {1, 1, 1});
  }
  expect_vec(thick.size(horse.find_joint("humerus_fl")), {1.2f, 1.0f, 1.2f});
}

}  // namespace
}  // namespace herd::anim
