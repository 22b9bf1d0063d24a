#include "herd/anim/locomotion.hpp"

#include <vector>

#include <gtest/gtest.h>

#include "contract_skeleton.hpp"
#include "herd/anim/local_to_model_job.hpp"
#include "herd/anim/skeleton_modifier.hpp"

namespace herd::anim {
namespace {

const Skeleton& horse() {
  static const Skeleton skeleton = build_skeleton(testing::contract_horse_skeleton()).value();
  return skeleton;
}

// Soles (ground point under each hoof at rest, carried by the hoof) of a pose.
std::vector<glm::vec3> soles(const Skeleton& skeleton, std::span<const Transform> pose) {
  std::vector<glm::mat4> rest(48);
  std::vector<glm::mat4> model(48);
  LocalToModelJob{skeleton.parents(), skeleton.rest_pose(), glm::mat4(1.0f), rest}.run();
  LocalToModelJob{skeleton.parents(), pose, glm::mat4(1.0f), model}.run();
  std::vector<glm::vec3> out;
  for (const char* name : {"hoof_fl", "hoof_fr", "hoof_hl", "hoof_hr"}) {
    const auto h = static_cast<std::size_t>(skeleton.find_joint(name));
    const glm::vec4 local = glm::inverse(rest[h]) * glm::vec4(rest[h][3].x, 0.0f, rest[h][3].z, 1.0f);
    out.emplace_back(model[h] * local);
  }
  return out;
}

SkeletonModifier legs(float front, float hind) {
  SkeletonModifier m;
  for (const char* bone : {"humerus_fl", "humerus_fr"}) m.scale_bone(bone, glm::vec3(front), true);
  for (const char* bone : {"femur_hl", "femur_hr"}) m.scale_bone(bone, glm::vec3(hind), true);
  return m;
}

TEST(Locomotion, UnmodifiedSkeletonNeedsNothing) {
  const Result<Locomotion> loco = compute_locomotion(horse(), horse().rest_pose());
  ASSERT_TRUE(loco) << loco.error().message;
  EXPECT_NEAR(loco->front_ratio, 1.0f, 1e-5f);
  EXPECT_NEAR(loco->hind_ratio, 1.0f, 1e-5f);
  EXPECT_NEAR(loco->ground_offset, 0.0f, 1e-5f);
  EXPECT_NEAR(loco->pitch, 0.0f, 1e-5f);
  EXPECT_NEAR(loco->stride_scale, 1.0f, 1e-5f);
  EXPECT_EQ(loco->root_joint, 0);
}

TEST(Locomotion, TallerLegsRaiseTheBodyByTheirExtraLength) {
  const std::vector<Transform> pose = legs(1.1f, 1.1f).apply(horse()).value();
  const Result<Locomotion> loco = compute_locomotion(horse(), pose);
  ASSERT_TRUE(loco) << loco.error().message;
  EXPECT_NEAR(loco->front_ratio, 1.1f, 1e-4f);
  EXPECT_NEAR(loco->hind_ratio, 1.1f, 1e-4f);
  EXPECT_NEAR(loco->stride_scale, 1.1f, 1e-4f);
  // Shoulder at 1.25 m and hip at 1.35 m above the soles: both legs grow 10 %, but the
  // front legs by 12.5 cm and the hind by 13.5 cm, so the body pitches a little too.
  std::vector<Transform> placed = pose;
  apply_locomotion(*loco, placed);
  for (const glm::vec3& sole : soles(horse(), placed)) EXPECT_NEAR(sole.y, 0.0f, 1e-4f);
  EXPECT_GT(loco->ground_offset, 0.12f);
  EXPECT_LT(loco->ground_offset, 0.14f);
  // Without the offset the soles are underground.
  for (const glm::vec3& sole : soles(horse(), pose)) EXPECT_LT(sole.y, -0.1f);
}

TEST(Locomotion, ShorterFrontLegsPitchTheBodyForward) {
  const std::vector<Transform> pose = legs(0.9f, 1.05f).apply(horse()).value();
  const Result<Locomotion> loco = compute_locomotion(horse(), pose);
  ASSERT_TRUE(loco) << loco.error().message;
  EXPECT_NEAR(loco->front_ratio, 0.9f, 1e-4f);
  EXPECT_NEAR(loco->hind_ratio, 1.05f, 1e-4f);
  EXPECT_NEAR(loco->stride_scale, 0.975f, 1e-4f);
  EXPECT_GT(loco->pitch, 0.0f);  // positive about +X: the front goes down
  std::vector<Transform> placed = pose;
  apply_locomotion(*loco, placed);
  for (const glm::vec3& sole : soles(horse(), placed)) EXPECT_NEAR(sole.y, 0.0f, 1e-4f);
}

TEST(Locomotion, ThickerLegsKeepTheirLength) {
  SkeletonModifier weight;
  for (const char* bone : {"humerus_fl", "humerus_fr", "femur_hl", "femur_hr"}) {
    weight.scale_bone(bone, {1.2f, 1.0f, 1.2f}, false);
  }
  weight.scale_bone("belly", glm::vec3(1.3f), true);
  const Result<Locomotion> loco = compute_locomotion(horse(), weight.apply(horse()).value());
  ASSERT_TRUE(loco) << loco.error().message;
  // The elbow and stifle move a little (the scaled bones' ends), the heights do not.
  EXPECT_NEAR(loco->ground_offset, 0.0f, 1e-4f);
  EXPECT_NEAR(loco->front_ratio, 1.0f, 0.03f);
}

TEST(Locomotion, ApplyScalesRootMotionAboutTheRest) {
  Locomotion loco;
  loco.stride_scale = 2.0f;
  loco.ground_offset = 0.1f;
  loco.root_rest = {0.0f, 0.0f, -0.4f};
  std::vector<Transform> pose(horse().rest_pose().begin(), horse().rest_pose().end());
  pose[0].translation = {0.0f, 0.02f, 0.6f};  // bobbed up 2 cm, walked 1 m
  apply_locomotion(loco, pose);
  EXPECT_NEAR(pose[0].translation.y, 0.14f, 1e-6f);
  EXPECT_NEAR(pose[0].translation.z, 1.6f, 1e-6f);
}

TEST(Locomotion, MissingLegJointsAreAnError) {
  const Skeleton chain = build_skeleton(testing::chain_skeleton()).value();
  const Result<Locomotion> loco = compute_locomotion(chain, chain.rest_pose());
  ASSERT_FALSE(loco);
  EXPECT_NE(loco.error().message.find("skeleton 'chain'"), std::string::npos) << loco.error().message;
  EXPECT_NE(loco.error().message.find("humerus_fl"), std::string::npos) << loco.error().message;
  EXPECT_FALSE(compute_locomotion(horse(), std::span<const Transform>{}));
}

TEST(Locomotion, RootVelocityIsTheDisplacementPerCycle) {
  RawClip raw{"move", 2.0f, {{0, ChannelTarget::translation, Interpolation::linear, {0.0f, 1.0f, 2.0f},
                               {0, 0, 0, 0, 0.1f, 0.5f, 0, 0, 3.0f}}}};
  const Clip clip = build_clip(raw, horse()).value();
  const glm::vec3 v = root_velocity(clip, 0);
  EXPECT_NEAR(v.z, 1.5f, 1e-6f);
  EXPECT_NEAR(v.y, 0.0f, 1e-6f);
  EXPECT_EQ(root_velocity(clip, 1), glm::vec3(0.0f));
}

}  // namespace
}  // namespace herd::anim
