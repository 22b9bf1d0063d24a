#include "herd/anim/sampling_job.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "contract_skeleton.hpp"

namespace herd::anim {
namespace {

constexpr float eps = 1e-5f;

struct Fixture {
  Skeleton skeleton = build_skeleton(testing::chain_skeleton()).value();
  std::vector<Transform> output = std::vector<Transform>(5);

  Clip clip(std::vector<RawChannel> channels, float duration = 2.0f) const {
    RawClip raw{"test", duration, std::move(channels)};
    Result<Clip> built = build_clip(raw, skeleton);
    EXPECT_TRUE(built) << built.error().message;
    return std::move(built).value();
  }
  void sample(const Clip& c, float time, bool looping = true, RotationBlend blend = RotationBlend::slerp) {
    SamplingJob job;
    job.clip = &c;
    job.time = time;
    job.looping = looping;
    job.rotation_blend = blend;
    job.rest = skeleton.rest_pose();
    job.output = output;
    ASSERT_TRUE(job.validate());
    ASSERT_TRUE(job.run());
  }
};

void expect_vec(glm::vec3 actual, glm::vec3 expected, float tolerance = eps) {
  EXPECT_NEAR(actual.x, expected.x, tolerance);
  EXPECT_NEAR(actual.y, expected.y, tolerance);
  EXPECT_NEAR(actual.z, expected.z, tolerance);
}

void expect_quat(glm::quat actual, float x, float y, float z, float w, float tolerance = eps) {
  EXPECT_NEAR(actual.x, x, tolerance);
  EXPECT_NEAR(actual.y, y, tolerance);
  EXPECT_NEAR(actual.z, z, tolerance);
  EXPECT_NEAR(actual.w, w, tolerance);
}

TEST(SamplingJob, StepHoldsEachKeyUntilTheNext) {
  Fixture f;
  const Clip c = f.clip({{2, ChannelTarget::translation, Interpolation::step, {0.0f, 1.0f, 1.5f}, {1, 0, 0, 2, 0, 0, 3, 0, 0}}});
  f.sample(c, 0.5f);
  expect_vec(f.output[2].translation, {1, 0, 0});
  f.sample(c, 1.0f);
  expect_vec(f.output[2].translation, {2, 0, 0});
  f.sample(c, 1.49f);
  expect_vec(f.output[2].translation, {2, 0, 0});
  f.sample(c, 1.9f);  // past the last key: held
  expect_vec(f.output[2].translation, {3, 0, 0});
}

TEST(SamplingJob, LinearTranslationAndScale) {
  Fixture f;
  const Clip c = f.clip({{1, ChannelTarget::translation, Interpolation::linear, {0.5f, 1.5f}, {0, 0, 0, 2, 4, -6}},
                         {3, ChannelTarget::scale, Interpolation::linear, {0.0f, 2.0f}, {1, 1, 1, 3, 2, 1}}});
  f.sample(c, 0.75f);
  expect_vec(f.output[1].translation, {0.5f, 1.0f, -1.5f});
  expect_vec(f.output[3].scale, {1.75f, 1.375f, 1.0f});
  f.sample(c, 0.25f);  // before the first key: held
  expect_vec(f.output[1].translation, {0, 0, 0});
  // Joints without tracks keep the rest pose; so do the other properties of animated joints.
  expect_vec(f.output[2].translation, {0, 1, 0});
  expect_vec(f.output[1].scale, {1, 1, 1});
  expect_vec(f.output[3].translation, {0, 1, 0});
}

// Identity to 90 degrees about +Y over one second.
std::vector<RawChannel> quarter_turn() {
  const float h = std::sqrt(0.5f);
  return {{2, ChannelTarget::rotation, Interpolation::linear, {0.0f, 1.0f}, {0, 0, 0, 1, 0, h, 0, h}}};
}

TEST(SamplingJob, SlerpHasConstantAngularSpeed) {
  Fixture f;
  const Clip c = f.clip(quarter_turn());
  f.sample(c, 0.25f);
  // 22.5 degrees about +Y: (0, sin 11.25°, 0, cos 11.25°).
  expect_quat(f.output[2].rotation, 0.0f, 0.19509032f, 0.0f, 0.98078528f);
  f.sample(c, 0.5f);
  expect_quat(f.output[2].rotation, 0.0f, 0.38268343f, 0.0f, 0.92387953f);
}

TEST(SamplingJob, NlerpNormalisesTheLinearBlend) {
  Fixture f;
  const Clip c = f.clip(quarter_turn());
  f.sample(c, 0.25f, true, RotationBlend::nlerp);
  // 0.75·(0,0,0,1) + 0.25·(0, .70711, 0, .70711) = (0, .17678, 0, .92678), length .94349.
  expect_quat(f.output[2].rotation, 0.0f, 0.18736f, 0.0f, 0.98229f, 1e-4f);
  // At the midpoint both blends agree.
  f.sample(c, 0.5f, true, RotationBlend::nlerp);
  expect_quat(f.output[2].rotation, 0.0f, 0.38268343f, 0.0f, 0.92387953f);
}

TEST(SamplingJob, RotationTakesTheShortWay) {
  Fixture f;
  const float h = std::sqrt(0.5f);
  // The second key is -(90° about +Y): the same rotation, stored on the far hemisphere.
  const Clip c = f.clip({{2, ChannelTarget::rotation, Interpolation::linear, {0.0f, 1.0f}, {0, 0, 0, 1, 0, -h, 0, -h}}});
  f.sample(c, 0.5f);
  const glm::quat q = f.output[2].rotation;
  const float angle = 2.0f * std::acos(std::min(1.0f, std::abs(q.w)));
  EXPECT_NEAR(angle, glm::radians(45.0f), 1e-4f);
}

TEST(SamplingJob, CubicSplineFollowsHermiteBasis) {
  Fixture f;
  // One translation key pair over 2 s: x from 0 (out-tangent 1) to 1 (in-tangent 0).
  // p(u) = h00·0 + h10·2·1 + h01·1 + h11·2·0 with u = 0.5: 0.125·2 + 0.5 = 0.75.
  // At u = 0.25: h10 = 0.140625, h01 = 0.15625 → 0.28125 + 0.15625 = 0.4375.
  const Clip c = f.clip({{1, ChannelTarget::translation, Interpolation::cubic_spline, {0.0f, 2.0f},
                          {9, 9, 9, 0, 0, 0, 1, 0, 0, /*key 1*/ 0, 0, 0, 1, 0, 0, 7, 7, 7}}});
  f.sample(c, 1.0f);
  expect_vec(f.output[1].translation, {0.75f, 0.0f, 0.0f});
  f.sample(c, 0.5f);
  expect_vec(f.output[1].translation, {0.4375f, 0.0f, 0.0f});
  f.sample(c, 2.0f, false);  // at a key: its value, tangents ignored
  expect_vec(f.output[1].translation, {1, 0, 0});
}

TEST(SamplingJob, CubicSplineRotationIsNormalised) {
  Fixture f;
  const float h = std::sqrt(0.5f);
  const Clip c = f.clip({{2, ChannelTarget::rotation, Interpolation::cubic_spline, {0.0f, 1.0f},
                          {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, /*key 1*/ 0, 0, 0, 0, 0, h, 0, h, 0, 0, 0, 0}}});
  f.sample(c, 0.5f);
  // Zero tangents: h00 = h01 = 0.5, so the midpoint is the normalised average of the keys.
  expect_quat(f.output[2].rotation, 0.0f, 0.38268343f, 0.0f, 0.92387953f);
}

TEST(SamplingJob, LoopingWrapsAndClampingHolds) {
  Fixture f;
  const Clip c = f.clip({{1, ChannelTarget::translation, Interpolation::linear, {0.0f, 2.0f}, {0, 0, 0, 4, 0, 0}}});
  f.sample(c, 2.5f);
  expect_vec(f.output[1].translation, {1, 0, 0});
  f.sample(c, -0.5f);
  expect_vec(f.output[1].translation, {3, 0, 0});
  f.sample(c, 6.0f);  // a whole number of cycles: back at the start
  expect_vec(f.output[1].translation, {0, 0, 0});
  f.sample(c, 2.5f, false);
  expect_vec(f.output[1].translation, {4, 0, 0});
  f.sample(c, -1.0f, false);
  expect_vec(f.output[1].translation, {0, 0, 0});
}

TEST(SamplingJob, RetargetsTranslationAndScaleOntoAnotherRestPose) {
  Fixture f;
  const Clip c = f.clip({{1, ChannelTarget::translation, Interpolation::linear, {0.0f, 2.0f}, {0, 1, 0, 0, 1, 2}},
                         {1, ChannelTarget::scale, Interpolation::step, {0.0f}, {2, 2, 2}},
                         {2, ChannelTarget::rotation, Interpolation::step, {0.0f}, {0, 0, 1, 0}}});
  std::vector<Transform> shape(f.skeleton.rest_pose().begin(), f.skeleton.rest_pose().end());
  shape[1].translation = {0.0f, 1.5f, 0.0f};
  shape[1].scale = {1.0f, 3.0f, 1.0f};
  SamplingJob job;
  job.clip = &c;
  job.time = 1.0f;
  job.rest = shape;
  job.reference = f.skeleton.rest_pose();
  job.output = f.output;
  ASSERT_TRUE(job.run());
  // Rest (0, 1, 0); the clip moves it by (0, 0, 1) at t = 1: the shape's 1.5 stays underneath.
  expect_vec(f.output[1].translation, {0.0f, 1.5f, 1.0f});
  expect_vec(f.output[1].scale, {2.0f, 6.0f, 2.0f});
  expect_quat(f.output[2].rotation, 0, 0, 1, 0);
  // Without a reference the same clip is absolute.
  job.reference = {};
  ASSERT_TRUE(job.run());
  expect_vec(f.output[1].translation, {0.0f, 1.0f, 1.0f});
  expect_vec(f.output[1].scale, {2.0f, 2.0f, 2.0f});
}

TEST(SamplingJob, ValidateRejectsWrongSpans) {
  Fixture f;
  const Clip c = f.clip(quarter_turn());
  std::vector<Transform> short_output(4);
  SamplingJob job;
  EXPECT_FALSE(job.validate());
  job.clip = &c;
  job.rest = f.skeleton.rest_pose();
  job.output = short_output;
  EXPECT_FALSE(job.validate());
  EXPECT_FALSE(job.run());
  job.output = f.output;
  EXPECT_TRUE(job.validate());
  job.reference = short_output;
  EXPECT_FALSE(job.validate());
  job.reference = {};
  job.time = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(job.validate());
  // A failed run writes nothing.
  f.output[0].translation = {7, 7, 7};
  EXPECT_FALSE(job.run());
  expect_vec(f.output[0].translation, {7, 7, 7});
}

}  // namespace
}  // namespace herd::anim
