#include "herd/anim/baked_clip.hpp"

#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include "contract_skeleton.hpp"
#include "herd/anim/sampling_job.hpp"

namespace herd::anim {
namespace {

struct Fixture {
  Skeleton skeleton = build_skeleton(testing::chain_skeleton()).value();
  Clip clip = build_clip(RawClip{"c", 2.0f,
                                 {{1, ChannelTarget::translation, Interpolation::linear, {0.0f, 2.0f}, {0, 1, 0, 0, 3, 0}},
                                  {2, ChannelTarget::rotation, Interpolation::linear, {0.0f, 2.0f},
                                   {0, 0, 0, 1, 0, 0, 1, 0}},
                                  {3, ChannelTarget::scale, Interpolation::step, {0.0f, 1.0f}, {2, 2, 2, 4, 1, 1}}}},
                         skeleton)
                  .value();
};

TEST(BakedClip, FramesMatchSamplingRelativeToTheRestPose) {
  Fixture f;
  const Result<BakedClip> baked = bake_clip(f.clip, f.skeleton, 8);
  ASSERT_TRUE(baked) << baked.error().message;
  EXPECT_EQ(baked->num_frames(), 8);
  EXPECT_EQ(baked->num_joints(), 5);
  EXPECT_FLOAT_EQ(baked->duration(), 2.0f);
  std::vector<Transform> pose(5);
  for (int frame = 0; frame < 8; ++frame) {
    SamplingJob job{&f.clip, static_cast<float>(frame) * 0.25f, true, RotationBlend::slerp, f.skeleton.rest_pose(), {}, pose};
    ASSERT_TRUE(job.run());
    const std::span<const BakedJoint> joints = baked->frame(frame);
    for (std::size_t j = 0; j < 5; ++j) {
      const glm::mat3 r = glm::mat3_cast(pose[j].rotation);
      for (int c = 0; c < 3; ++c) {
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(joints[j].rotation[c][k], r[c][k], 1e-6f);
        EXPECT_EQ(joints[j].rotation[c].w, 0.0f);
      }
      const glm::vec3 delta = pose[j].translation - f.skeleton.rest_pose()[j].translation;
      EXPECT_NEAR(glm::distance(glm::vec3(joints[j].translation_delta), delta), 0.0f, 1e-6f);
      EXPECT_NEAR(glm::distance(glm::vec3(joints[j].scale_ratio), pose[j].scale), 0.0f, 1e-6f);  // rest scale 1
    }
  }
  // Hand values at frame 2 (t = 0.5): joint a moved up 0.5 m; c doubled.
  EXPECT_NEAR(baked->frame(2)[1].translation_delta.y, 0.5f, 1e-6f);
  EXPECT_EQ(baked->frame(2)[3].scale_ratio, glm::vec4(2.0f, 2.0f, 2.0f, 0.0f));
  EXPECT_EQ(baked->frame(5)[3].scale_ratio, glm::vec4(4.0f, 1.0f, 1.0f, 0.0f));
  // Joints 0 and 4 are never animated; every inverse bind of the chain is a translation.
  const std::vector<std::uint8_t> flags(baked->joint_flags().begin(), baked->joint_flags().end());
  EXPECT_EQ(flags, (std::vector<std::uint8_t>{3, 2, 2, 2, 3}));
}

TEST(BakedClip, FrameAtRoundsAndLoops) {
  Fixture f;
  const BakedClip baked = bake_clip(f.clip, f.skeleton, 8).value();
  EXPECT_EQ(baked.frame_at(0.0f), 0);
  EXPECT_EQ(baked.frame_at(0.26f), 1);
  EXPECT_EQ(baked.frame_at(0.37f), 1);
  EXPECT_EQ(baked.frame_at(0.38f), 2);
  EXPECT_EQ(baked.frame_at(1.9f), 0);  // nearer the next cycle's first frame
  EXPECT_EQ(baked.frame_at(2.5f), 2);
  EXPECT_EQ(baked.frame_at(-0.25f), 7);
}

TEST(BakedClip, RejectsBadRequests) {
  Fixture f;
  const Result<BakedClip> none = bake_clip(f.clip, f.skeleton, 0);
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("clip 'c'"), std::string::npos) << none.error().message;
  const Skeleton horse = build_skeleton(testing::contract_horse_skeleton()).value();
  const Result<BakedClip> other = bake_clip(f.clip, horse, 4);
  ASSERT_FALSE(other);
  EXPECT_NE(other.error().message.find("skeleton 'contract_horse' has 48"), std::string::npos) << other.error().message;
}

}  // namespace
}  // namespace herd::anim
