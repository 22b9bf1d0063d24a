#include "herd/anim/local_to_model_job.hpp"

#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include "contract_skeleton.hpp"
#include "herd/anim/skeleton.hpp"

namespace herd::anim {
namespace {

void expect_vec(glm::vec3 actual, glm::vec3 expected) {
  EXPECT_NEAR(actual.x, expected.x, 1e-5f);
  EXPECT_NEAR(actual.y, expected.y, 1e-5f);
  EXPECT_NEAR(actual.z, expected.z, 1e-5f);
}

glm::vec3 position(const glm::mat4& m) { return glm::vec3(m[3]); }

TEST(LocalToModelJob, ToMatrixIsTranslateRotateScale) {
  Transform t;
  t.translation = {1, 2, 3};
  t.rotation = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 0, 1));
  t.scale = {2, 3, 4};
  const glm::mat4 m = to_matrix(t);
  // x axis → scaled by 2 then turned onto +Y; then moved.
  expect_vec(glm::vec3(m * glm::vec4(1, 0, 0, 1)), {1, 4, 3});
  expect_vec(glm::vec3(m * glm::vec4(0, 1, 0, 1)), {-2, 2, 3});
  expect_vec(glm::vec3(m * glm::vec4(0, 0, 1, 1)), {1, 2, 7});
}

TEST(LocalToModelJob, ComposesParentsBeforeChildren) {
  const Skeleton skeleton = build_skeleton(testing::chain_skeleton()).value();
  std::vector<Transform> local(skeleton.rest_pose().begin(), skeleton.rest_pose().end());
  // Turn 'a' 90° about +Z: its children b, c (up +Y) swing onto -X; d (at +X) onto +Y.
  local[1].rotation = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 0, 1));
  // Scale 'b' by 2: c, one metre above it, ends up two metres away.
  local[2].scale = glm::vec3(2.0f);
  std::vector<glm::mat4> model(5);
  LocalToModelJob job;
  job.parents = skeleton.parents();
  job.local = local;
  job.output = model;
  ASSERT_TRUE(job.validate());
  ASSERT_TRUE(job.run());
  expect_vec(position(model[0]), {0, 0, 0});
  expect_vec(position(model[1]), {0, 1, 0});
  expect_vec(position(model[2]), {-1, 1, 0});
  expect_vec(position(model[3]), {-3, 1, 0});
  expect_vec(position(model[4]), {0, 2, 0});
  // A root transform moves everything.
  job.root = glm::translate(glm::mat4(1.0f), glm::vec3(10, 0, 0));
  ASSERT_TRUE(job.run());
  expect_vec(position(model[3]), {7, 1, 0});
}

TEST(LocalToModelJob, RestPoseGivesTheBindPositions) {
  const RawSkeleton raw = testing::contract_horse_skeleton();
  const Skeleton skeleton = build_skeleton(raw).value();
  std::vector<glm::mat4> model(48);
  LocalToModelJob job{skeleton.parents(), skeleton.rest_pose(), glm::mat4(1.0f), model};
  ASSERT_TRUE(job.run());
  const int hoof = skeleton.find_joint("hoof_fl");
  expect_vec(position(model[static_cast<std::size_t>(hoof)]), {0.18f, 0.08f, 0.66f});
}

TEST(LocalToModelJob, ValidateRejectsBadInputs) {
  std::vector<int> parents = {-1, 0, 1};
  std::vector<Transform> local(3);
  std::vector<glm::mat4> model(3);
  LocalToModelJob job{parents, local, glm::mat4(1.0f), model};
  EXPECT_TRUE(job.validate());
  parents[1] = 2;  // a parent after its child
  EXPECT_FALSE(job.validate());
  parents[1] = 0;
  std::vector<glm::mat4> short_model(2);
  job.output = short_model;
  EXPECT_FALSE(job.validate());
  EXPECT_FALSE(job.run());
}

}  // namespace
}  // namespace herd::anim
