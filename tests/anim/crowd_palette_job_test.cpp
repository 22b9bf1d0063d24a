#include "herd/anim/crowd_palette_job.hpp"

#include <vector>

#include <gtest/gtest.h>

#include "contract_skeleton.hpp"
#include "herd/anim/horse.hpp"
#include "herd/anim/horse_walk.hpp"
#include "herd/anim/local_to_model_job.hpp"
#include "herd/anim/sampling_job.hpp"
#include "herd/anim/skeleton_modifier.hpp"
#include "herd/anim/skinning_palette_job.hpp"

namespace herd::anim {
namespace {

struct Herd {
  Skeleton skeleton = build_skeleton(build_horse_skeleton()).value();
  Clip clip = build_clip(build_walk_clip(build_horse_skeleton()).value(), skeleton).value();
  BakedClip baked = bake_clip(clip, skeleton, walk_frames).value();
};

// The generic path the fused job must reproduce.
std::vector<glm::mat4> reference_palette(const Herd& herd, std::span<const Transform> shape,
                                         const Locomotion* locomotion, int frame) {
  std::vector<Transform> pose(48);
  SamplingJob sample{&herd.clip, static_cast<float>(frame) / walk_fps, true, RotationBlend::slerp, shape,
                     herd.skeleton.rest_pose(), pose};
  EXPECT_TRUE(sample.run());
  if (locomotion != nullptr) apply_locomotion(*locomotion, pose);
  std::vector<glm::mat4> model(48);
  std::vector<glm::mat4> palette(48);
  EXPECT_TRUE((LocalToModelJob{herd.skeleton.parents(), pose, glm::mat4(1.0f), model}.run()));
  EXPECT_TRUE((SkinningPaletteJob{model, herd.skeleton.inverse_binds(), palette}.run()));
  return palette;
}

void expect_same(const std::vector<glm::mat4>& a, const std::vector<glm::mat4>& b) {
  for (std::size_t j = 0; j < a.size(); ++j) {
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 4; ++r) ASSERT_NEAR(a[j][c][r], b[j][c][r], 2e-5f) << "joint " << j;
    }
  }
}

TEST(CrowdPaletteJob, MatchesSamplingLocalToModelAndPalette) {
  const Herd herd;
  SkeletonModifier modifier;
  for (const char* bone : {"humerus_fl", "humerus_fr"}) modifier.scale_bone(bone, glm::vec3(1.07f), true);
  for (const char* bone : {"femur_hl", "femur_hr"}) modifier.scale_bone(bone, glm::vec3(0.95f), true);
  modifier.scale_bone("belly", {1.2f, 1.1f, 1.0f}, false).scale_bone("tail_1", {1.0f, 1.0f, 1.2f}, true);
  const std::vector<Transform> shape = modifier.apply(herd.skeleton).value();
  const Locomotion locomotion = compute_locomotion(herd.skeleton, shape).value();
  ASSERT_NE(locomotion.pitch, 0.0f);
  std::vector<glm::vec3> translations;
  std::vector<glm::vec3> scales;
  for (const Transform& t : shape) {
    translations.push_back(t.translation);
    scales.push_back(t.scale);
  }
  std::vector<glm::mat4> model(48);
  std::vector<glm::mat4> palette(48);
  for (const int frame : {0, 1, 33, 64, 97, 129}) {
    for (const Locomotion* loco : {static_cast<const Locomotion*>(nullptr), &locomotion}) {
      CrowdPaletteJob job{&herd.baked, frame, herd.skeleton.parents(), herd.skeleton.inverse_binds(),
                          translations, scales, loco, model, palette};
      ASSERT_TRUE(job.validate());
      ASSERT_TRUE(job.run());
      expect_same(palette, reference_palette(herd, shape, loco, frame));
    }
  }
}

TEST(CrowdPaletteJob, RestShapeAtRestIsIdentityAwayFromTheClip) {
  const Herd herd;
  // A clip with no tracks bakes the rest pose; its palette is the identity.
  const Clip still = build_clip(RawClip{"still", 1.0f, {}}, herd.skeleton).value();
  const BakedClip baked = bake_clip(still, herd.skeleton, 1).value();
  std::vector<glm::vec3> translations;
  std::vector<glm::vec3> scales;
  for (const Transform& t : herd.skeleton.rest_pose()) {
    translations.push_back(t.translation);
    scales.push_back(t.scale);
  }
  std::vector<glm::mat4> model(48);
  std::vector<glm::mat4> palette(48);
  CrowdPaletteJob job{&baked, 0, herd.skeleton.parents(), herd.skeleton.inverse_binds(), translations, scales,
                      nullptr, model, palette};
  ASSERT_TRUE(job.run());
  for (const glm::mat4& m : palette) {
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 4; ++r) EXPECT_NEAR(m[c][r], c == r ? 1.0f : 0.0f, 1e-5f);
    }
  }
}

TEST(CrowdPaletteJob, ValidateRejectsBadInputs) {
  const Herd herd;
  std::vector<glm::vec3> translations(48);
  std::vector<glm::vec3> scales(48, glm::vec3(1.0f));
  std::vector<glm::mat4> model(48);
  std::vector<glm::mat4> palette(47);
  CrowdPaletteJob job{&herd.baked, 0, herd.skeleton.parents(), herd.skeleton.inverse_binds(), translations, scales,
                      nullptr, model, palette};
  EXPECT_FALSE(job.validate());
  EXPECT_FALSE(job.run());
  std::vector<glm::mat4> full(48);
  job.palette = full;
  EXPECT_TRUE(job.validate());
  job.frame = walk_frames;
  EXPECT_FALSE(job.validate());
  job.frame = 0;
  Locomotion bad;
  bad.root_joint = 48;
  job.locomotion = &bad;
  EXPECT_FALSE(job.validate());
  job.clip = nullptr;
  EXPECT_FALSE(job.validate());
}

}  // namespace
}  // namespace herd::anim
