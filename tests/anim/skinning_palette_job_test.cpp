#include "herd/anim/skinning_palette_job.hpp"

#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include "contract_skeleton.hpp"
#include "herd/anim/local_to_model_job.hpp"
#include "herd/anim/skeleton.hpp"

namespace herd::anim {
namespace {

void expect_identity(const glm::mat4& m) {
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(m[c][r], c == r ? 1.0f : 0.0f, 1e-5f) << c << "," << r;
  }
}

std::vector<glm::mat4> palette_of(const Skeleton& skeleton, std::span<const Transform> pose) {
  const auto n = static_cast<std::size_t>(skeleton.num_joints());
  std::vector<glm::mat4> model(n);
  std::vector<glm::mat4> palette(n);
  LocalToModelJob to_model{skeleton.parents(), pose, glm::mat4(1.0f), model};
  EXPECT_TRUE(to_model.run());
  SkinningPaletteJob job{model, skeleton.inverse_binds(), palette};
  EXPECT_TRUE(job.validate());
  EXPECT_TRUE(job.run());
  return palette;
}

TEST(SkinningPaletteJob, RestPoseGivesIdentity) {
  for (const RawSkeleton& raw : {testing::chain_skeleton(), testing::contract_horse_skeleton()}) {
    const Skeleton skeleton = build_skeleton(raw).value();
    for (const glm::mat4& m : palette_of(skeleton, skeleton.rest_pose())) expect_identity(m);
  }
}

TEST(SkinningPaletteJob, MovesBindPoseVerticesWithTheirJoint) {
  const Skeleton skeleton = build_skeleton(testing::chain_skeleton()).value();
  std::vector<Transform> pose(skeleton.rest_pose().begin(), skeleton.rest_pose().end());
  pose[1].rotation = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 0, 1));
  const std::vector<glm::mat4> palette = palette_of(skeleton, pose);
  // A vertex bound to 'b' at the bind-pose point (0, 2.5, 0), half-way up b, turns about 'a'
  // at (0, 1, 0) onto (-1.5, 1, 0).
  const glm::vec4 moved = palette[2] * glm::vec4(0.0f, 2.5f, 0.0f, 1.0f);
  EXPECT_NEAR(moved.x, -1.5f, 1e-5f);
  EXPECT_NEAR(moved.y, 1.0f, 1e-5f);
  EXPECT_NEAR(moved.z, 0.0f, 1e-5f);
  expect_identity(palette[0]);
}

TEST(SkinningPaletteJob, ValidateRejectsMismatchedSpans) {
  std::vector<glm::mat4> model(3);
  std::vector<glm::mat4> binds(2);
  std::vector<glm::mat4> out(3);
  SkinningPaletteJob job{model, binds, out};
  EXPECT_FALSE(job.validate());
  EXPECT_FALSE(job.run());
}

}  // namespace
}  // namespace herd::anim
