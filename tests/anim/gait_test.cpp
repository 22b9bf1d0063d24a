#include "herd/anim/gait.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "herd/anim/foot_lock.hpp"
#include "herd/anim/gltf.hpp"
#include "herd/anim/horse.hpp"
#include "herd/anim/local_to_model_job.hpp"
#include "herd/anim/locomotion.hpp"
#include "herd/anim/sampling_job.hpp"
#include "herd/anim/skeleton_modifier.hpp"
#include "walker_model.hpp"

namespace herd::anim {
namespace {

struct Loaded {
  Model model;
  Skeleton skeleton;
  std::vector<Clip> clips;
};

Loaded prepare(Model model) {
  Loaded out;
  out.skeleton = build_skeleton(model.skeleton).value();
  for (const RawClip& raw : model.clips) out.clips.push_back(build_clip(raw, out.skeleton).value());
  out.model = std::move(model);
  return out;
}

const Loaded& horse() {
  static const Loaded loaded = prepare(build_horse(64));
  return loaded;
}

std::vector<std::string> foot_names(const Skeleton& skeleton, const Gait& gait) {
  std::vector<std::string> names;
  for (const Foot& foot : gait.feet)
    names.push_back(skeleton.joint_names()[static_cast<std::size_t>(foot.joint)]);
  return names;
}

TEST(Gait, RootJointIsTheParentlessJointWithTheMostDescendants) {
  RawSkeleton raw;
  raw.name = "two roots";
  raw.joints = {{"stray", -1, {}, glm::mat4(1.0f)},
                {"base", -1, {}, glm::mat4(1.0f)},
                {"a", 1, {}, glm::mat4(1.0f)},
                {"b", 2, {}, glm::mat4(1.0f)}};
  EXPECT_EQ(root_joint(build_skeleton(raw).value()), 1);
  EXPECT_EQ(root_joint(horse().skeleton), 0);
}

TEST(Gait, ContactSamplesAreThePosesWithinAContact) {
  // On 10 poses a cycle: phases 0.2..0.55 hold poses 2..5.
  EXPECT_EQ(contact_samples({0.2f, 0.55f}, 10).first, 2);
  EXPECT_EQ(contact_samples({0.2f, 0.55f}, 10).end, 6);
  // Wrapping round: 0.8..0.15 holds poses 8, 9, 10 (0 a cycle on) and 11 (1).
  EXPECT_EQ(contact_samples({0.8f, 0.15f}, 10).first, 8);
  EXPECT_EQ(contact_samples({0.8f, 0.15f}, 10).end, 12);
  // A start within the last pose's step begins at the next cycle's first pose: 0.95..0.3 holds
  // poses 0..2, not a cycle and a third.
  EXPECT_EQ(contact_samples({0.95f, 0.3f}, 10).first, 0);
  EXPECT_EQ(contact_samples({0.95f, 0.3f}, 10).end, 3);
  // Between two poses: none.
  const ContactSamples none = contact_samples({0.21f, 0.29f}, 10);
  EXPECT_LE(none.end, none.first);
}

TEST(Gait, ForwardAxesParseAndPrint) {
  EXPECT_EQ(parse_forward("+Z"), glm::vec3(0.0f, 0.0f, 1.0f));
  EXPECT_EQ(parse_forward("-x"), glm::vec3(-1.0f, 0.0f, 0.0f));
  EXPECT_FALSE(parse_forward("+y"));
  EXPECT_FALSE(parse_forward("forward"));
  EXPECT_EQ(forward_name({0.0f, 0.0f, -1.0f}), "-z");
  EXPECT_EQ(forward_name({0.9f, 0.0f, 0.2f}), "+x");
}

TEST(Gait, UnitsFromTheModelsSize) {
  EXPECT_EQ(metres_per_unit(model_bounds(horse().model)), 1.0f);
  EXPECT_EQ(metres_per_unit(model_bounds(testing::walker_model({.unit = 100.0f}))), 0.01f);
  EXPECT_EQ(metres_per_unit(model_bounds(testing::walker_model())), 1.0f);
}

TEST(Gait, AModelInCentimetresScaledToMetresWalksAsOneMadeInMetres) {
  Model model = testing::walker_model({.unit = 100.0f});
  scale_model(model, metres_per_unit(model_bounds(model)));
  const Bounds bounds = model_bounds(model);
  EXPECT_NEAR(bounds.max.y, 1.25f, 1e-5f);  // the skull's box
  const Loaded w = prepare(std::move(model));
  const Gait gait = analyse_gait(w.model, w.skeleton, w.clips[0]).value();
  EXPECT_NEAR(gait.speed, testing::walker_speed, 0.01f * testing::walker_speed);
  EXPECT_NEAR(gait.ground, -0.05f, 1e-5f);
}

TEST(Gait, TheBuiltInHorsesWalk) {
  const Loaded& h = horse();
  const Result<Gait> gait = analyse_gait(h.model, h.skeleton, h.clips[0]);
  ASSERT_TRUE(gait) << gait.error().message;
  EXPECT_TRUE(gait->root_motion);
  EXPECT_TRUE(gait->moves);
  EXPECT_EQ(forward_name(gait->forward), "+z");
  EXPECT_EQ(gait->root, 0);
  // The root's own mean velocity, which the simulation moves the horses at.
  EXPECT_NEAR(gait->speed, root_velocity(h.clips[0], 0).z, 1e-5f);
  EXPECT_NEAR(gait->stride, gait->speed * h.clips[0].duration(), 1e-5f);
  EXPECT_EQ(gait->strides_per_cycle, 1);
  EXPECT_EQ(foot_names(h.skeleton, *gait),
            (std::vector<std::string>{"hoof_fl", "hoof_fr", "hoof_hl", "hoof_hr"}));
  for (const Foot& foot : gait->feet) {
    const std::string& top = h.skeleton.joint_names()[static_cast<std::size_t>(foot.limb_top)];
    EXPECT_EQ(top.substr(0, top.size() - 3), foot.front ? "scapula" : "femur") << top;
    ASSERT_EQ(foot.contacts.size(), 1u);
    EXPECT_GT(foot.duty_factor, 0.55f);
    EXPECT_LT(foot.duty_factor, 0.8f);
  }
  // Hooves' soles touch y = 0, as the horse is modelled.
  EXPECT_NEAR(gait->ground, 0.0f, 0.01f);
  EXPECT_LT(contact_sliding(h.skeleton, h.clips[0], *gait), 0.02f);
}

TEST(Gait, AnInPlaceWalkGetsTheSpeedThatKeepsItsFeetStill) {
  for (const glm::vec3 forward : {glm::vec3(0.0f, 0.0f, 1.0f), glm::vec3(-1.0f, 0.0f, 0.0f)}) {
    for (const float unit : {1.0f, 100.0f}) {
      const Loaded w = prepare(testing::walker_model({.unit = unit, .forward = forward}));
      const Result<Gait> gait = analyse_gait(w.model, w.skeleton, w.clips[0]);
      ASSERT_TRUE(gait) << gait.error().message;
      SCOPED_TRACE(forward_name(forward) + " " + std::to_string(unit));
      EXPECT_FALSE(gait->root_motion);
      EXPECT_TRUE(gait->moves);
      EXPECT_EQ(gait->forward, forward);
      EXPECT_NEAR(gait->speed / unit, testing::walker_speed, 0.01f * testing::walker_speed);
      EXPECT_NEAR(gait->stride / unit, testing::walker_speed * testing::walker_cycle, 0.01f);
      EXPECT_EQ(gait->root_velocity, glm::vec3(0.0f));
      EXPECT_EQ(foot_names(w.skeleton, *gait),
                std::vector<std::string>(testing::walker_feet.begin(), testing::walker_feet.end()));
      for (const Foot& foot : gait->feet) {
        ASSERT_EQ(foot.contacts.size(), 1u);
        EXPECT_NEAR(foot.duty_factor, testing::walker_duty, 0.04f);
      }
      // The boxes around the paws reach 5 cm below the paw joints.
      EXPECT_NEAR(gait->ground / unit, -0.05f, 1e-4f);
      EXPECT_LT(contact_sliding(w.skeleton, w.clips[0], *gait) / unit, 0.02f);
    }
  }
}

TEST(Gait, ARootMotionWalkMovesAtItsRootsSpeed) {
  const Loaded w = prepare(testing::walker_model({.forward = {1.0f, 0.0f, 0.0f}, .root_motion = true}));
  const Result<Gait> gait = analyse_gait(w.skeleton, w.clips[0]);
  ASSERT_TRUE(gait) << gait.error().message;
  EXPECT_TRUE(gait->root_motion);
  EXPECT_TRUE(gait->root_translates);
  EXPECT_EQ(forward_name(gait->forward), "+x");
  EXPECT_NEAR(gait->speed, testing::walker_speed, 1e-4f);
  EXPECT_NEAR(gait->root_velocity.x, testing::walker_speed, 1e-4f);
  for (const Foot& foot : gait->feet) EXPECT_NEAR(foot.duty_factor, testing::walker_duty, 0.04f);
  // Joints only: the paw joints' own lowest point.
  EXPECT_NEAR(gait->ground, 0.0f, 1e-4f);
  EXPECT_LT(contact_sliding(w.skeleton, w.clips[0], *gait), 0.02f);
}

TEST(Gait, AGivenForwardAxisWins) {
  const Loaded w = prepare(testing::walker_model());
  const Result<Gait> gait = analyse_gait(w.skeleton, w.clips[0], {.forward = glm::vec3(0.0f, 0.0f, -1.0f)});
  ASSERT_TRUE(gait) << gait.error().message;
  EXPECT_TRUE(gait->forward_given);
  EXPECT_EQ(forward_name(gait->forward), "-z");
  // Walking backwards, the feet in contact would move with the body: nothing stands still.
  EXPECT_LT(gait->speed, 0.0f);
}

TEST(Gait, AClipThatStandsDoesNotMove) {
  Model model = testing::walker_model();
  model.clips[0].channels.clear();
  model.clips[0].channels.push_back(
      {1, ChannelTarget::rotation, Interpolation::linear, {0.0f}, {0.0f, 0.0f, 0.0f, 1.0f}});
  const Loaded w = prepare(std::move(model));
  const Result<Gait> gait = analyse_gait(w.skeleton, w.clips[0]);
  ASSERT_TRUE(gait) << gait.error().message;
  EXPECT_FALSE(gait->moves);
  EXPECT_EQ(gait->speed, 0.0f);
  for (const Foot& foot : gait->feet) EXPECT_EQ(foot.duty_factor, 1.0f);
}

TEST(Gait, ASkeletonWithoutLimbsIsAnError) {
  RawSkeleton raw;
  raw.name = "stick";
  raw.joints = {{"only", -1, {}, glm::mat4(1.0f)}};
  const Skeleton skeleton = build_skeleton(raw).value();
  RawClip clip{
      "idle", 1.0f, {{0, ChannelTarget::rotation, Interpolation::linear, {0.0f}, {0.0f, 0.0f, 0.0f, 1.0f}}}};
  const Result<Gait> gait = analyse_gait(skeleton, build_clip(clip, skeleton).value());
  ASSERT_FALSE(gait);
  EXPECT_EQ(gait.error().message, "clip 'idle': skeleton 'stick' has no limbs (no joint below another)");
}

TEST(Gait, LocomotionOfAnyModelPutsTheFeetOnTheGround) {
  const Loaded w = prepare(testing::walker_model({.unit = 100.0f}));
  const Gait gait = analyse_gait(w.model, w.skeleton, w.clips[0]).value();
  const Result<Locomotion> plain = compute_locomotion(w.skeleton, w.skeleton.rest_pose(), gait);
  ASSERT_TRUE(plain) << plain.error().message;
  EXPECT_NEAR(plain->ground_offset, -gait.ground, 1e-3f);  // the boxes' bottoms onto y = 0
  EXPECT_NEAR(plain->stride_scale, 1.0f, 1e-6f);
  EXPECT_EQ(plain->pitch, 0.0f);
  EXPECT_EQ(plain->root_joint, 0);
  // Shins and what hangs from them 20 % longer: the shin to the sole 5 cm under the paw (45 cm)
  // grows 9 cm, each limb from its thigh to the sole (85 cm) to 94 cm.
  SkeletonModifier longer;
  for (const char* shin : {"shin_a", "shin_b", "shin_c", "shin_d"})
    longer.scale_bone(shin, glm::vec3(1.2f), true);
  const std::vector<Transform> pose = longer.apply(w.skeleton).value();
  const Result<Locomotion> tall = compute_locomotion(w.skeleton, pose, gait);
  ASSERT_TRUE(tall) << tall.error().message;
  EXPECT_NEAR(tall->ground_offset - plain->ground_offset, 9.0f, 0.01f);
  EXPECT_NEAR(tall->stride_scale, 94.0f / 85.0f, 1e-4f);
}

TEST(Gait, LocomotionOfTheHorseIsTheHorseContracts) {
  const Loaded& h = horse();
  const Gait gait = analyse_gait(h.model, h.skeleton, h.clips[0]).value();
  SkeletonModifier m;
  m.scale_bone("femur_hl", glm::vec3(1.1f), true);
  m.scale_bone("femur_hr", glm::vec3(1.1f), true);
  const std::vector<Transform> pose = m.apply(h.skeleton).value();
  const Locomotion by_gait = compute_locomotion(h.skeleton, pose, gait).value();
  const Locomotion by_names = compute_locomotion(h.skeleton, pose).value();
  EXPECT_TRUE(has_horse_legs(h.skeleton));
  EXPECT_EQ(by_gait.ground_offset, by_names.ground_offset);
  EXPECT_EQ(by_gait.pitch, by_names.pitch);
  EXPECT_EQ(by_gait.stride_scale, by_names.stride_scale);
  EXPECT_EQ(by_gait.leg_tops, by_names.leg_tops);
}

#ifdef HERD_FOX_MODEL
// The Khronos sample Fox (CC-BY 4.0): centimetres, 24 joints named b_*, three in-place clips.
const Loaded& fox() {
  static const Loaded loaded = prepare(load_gltf(HERD_FOX_MODEL).value());
  return loaded;
}

TEST(GaitFox, FindsTheFoxsRootFeetAndUnits) {
  const Loaded& f = fox();
  EXPECT_EQ(f.skeleton.num_joints(), 24);
  EXPECT_EQ(f.skeleton.joint_names()[static_cast<std::size_t>(root_joint(f.skeleton))], "_rootJoint");
  EXPECT_EQ(metres_per_unit(model_bounds(f.model)), 0.01f);
  for (const Clip& clip : f.clips) {
    const Gait gait = analyse_gait(f.model, f.skeleton, clip).value();
    EXPECT_EQ(foot_names(f.skeleton, gait),
              (std::vector<std::string>{"b_RightHand_08", "b_LeftHand_011", "b_LeftFoot02_018",
                                        "b_RightFoot02_022"}))
        << clip.name();
    EXPECT_FALSE(gait.root_motion) << clip.name();
  }
}

TEST(GaitFox, SurveyStandsAndWalkWalksForward) {
  const Loaded& f = fox();
  ASSERT_EQ(f.clips.size(), 3u);
  EXPECT_EQ(f.clips[0].name(), "Survey");
  EXPECT_FALSE(analyse_gait(f.model, f.skeleton, f.clips[0]).value().moves);
  const Gait walk = analyse_gait(f.model, f.skeleton, f.clips[1]).value();
  EXPECT_TRUE(walk.moves);
  EXPECT_EQ(forward_name(walk.forward), "+z");
  // About 1.2 m/s with a stride of about 0.8 m, each paw on the ground about half the stride.
  EXPECT_GT(walk.speed, 100.0f);
  EXPECT_LT(walk.speed, 135.0f);
  EXPECT_EQ(walk.strides_per_cycle, 1);
  for (const Foot& foot : walk.feet) {
    EXPECT_EQ(foot.contacts.size(), 1u);
    EXPECT_GT(foot.duty_factor, 0.35f);
    EXPECT_LT(foot.duty_factor, 0.6f);
  }
  // The paws' lowest vertices, within a few centimetres of the model's origin.
  EXPECT_LT(std::abs(walk.ground), 4.0f);
}

TEST(GaitFox, TheWalksSpeedIsTheLeastSliding) {
  // The Fox's own clip moves a planted paw unevenly (its keys stop and start), so no one speed
  // keeps it still; the speed found slides less than any other.
  const Loaded& f = fox();
  const Gait walk = analyse_gait(f.model, f.skeleton, f.clips[1]).value();
  const float found = contact_sliding(f.skeleton, f.clips[1], walk);
  for (const float factor : {0.8f, 0.9f, 1.1f, 1.2f}) {
    Gait other = walk;
    other.speed *= factor;
    EXPECT_GT(contact_sliding(f.skeleton, f.clips[1], other), found) << factor;
  }
}
#endif

}  // namespace
}  // namespace herd::anim
