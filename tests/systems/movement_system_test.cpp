#include "herd/systems/movement_system.hpp"

#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "herd/anim/horse.hpp"
#include "herd/anim/horse_walk.hpp"
#include "herd/ecs/registry.hpp"
#include "herd/systems/simulation.hpp"
#include "herd/systems/skin_system.hpp"

namespace {

using namespace herd::systems;

TEST(MovementJob, FreeHorsesWalkAtTheirSpeed) {
  const std::vector<std::uint32_t> lanes{0, 1};
  const std::vector<float> z{0.0f, 5.0f};
  const std::vector<float> speeds{0.2f, 0.3f};
  std::vector<std::uint32_t> order(2);
  std::vector<float> distance(2), rate(2);
  const MovementJob job{0.5f, 3.0f, lanes, z, speeds, order, distance, rate};
  ASSERT_TRUE(job.run());
  EXPECT_FLOAT_EQ(distance[0], 0.1f);
  EXPECT_FLOAT_EQ(distance[1], 0.15f);
  EXPECT_FLOAT_EQ(rate[0], 1.0f);
  EXPECT_FLOAT_EQ(rate[1], 1.0f);
}

TEST(MovementJob, AFasterHorseFallsInBehindAndSlowsItsLegs) {
  // Lane 0: a slow horse 3.05 m ahead of a fast one; spacing 3.
  const std::vector<std::uint32_t> lanes{0, 0};
  const std::vector<float> z{0.0f, 3.05f};
  const std::vector<float> speeds{0.4f, 0.1f};
  std::vector<std::uint32_t> order(2);
  std::vector<float> distance(2), rate(2);
  const MovementJob job{1.0f, 3.0f, lanes, z, speeds, order, distance, rate};
  ASSERT_TRUE(job.run());
  EXPECT_FLOAT_EQ(distance[1], 0.1f);
  EXPECT_NEAR(distance[0], 0.15f, 1e-5f);  // up to 3 m behind where the slow one ends
  EXPECT_NEAR(rate[0], 0.15f / 0.4f, 1e-5f);
  EXPECT_FLOAT_EQ(rate[1], 1.0f);
}

TEST(MovementJob, NeverWalksBackwards) {
  const std::vector<std::uint32_t> lanes{2, 2};
  const std::vector<float> z{1.0f, 2.0f};  // already too close
  const std::vector<float> speeds{0.2f, 0.0f};
  std::vector<std::uint32_t> order(2);
  std::vector<float> distance(2), rate(2);
  const MovementJob job{1.0f, 3.0f, lanes, z, speeds, order, distance, rate};
  ASSERT_TRUE(job.run());
  EXPECT_EQ(distance[0], 0.0f);
  EXPECT_EQ(rate[0], 0.0f);
  EXPECT_EQ(distance[1], 0.0f);
}

TEST(MovementJob, RejectsMismatchedSpansAndBadTime) {
  const std::vector<std::uint32_t> lanes{0, 0};
  const std::vector<float> z{0.0f};
  const std::vector<float> speeds{0.2f, 0.2f};
  std::vector<std::uint32_t> order(2);
  std::vector<float> distance(2), rate(2);
  EXPECT_FALSE((MovementJob{0.1f, 1.0f, lanes, z, speeds, order, distance, rate}.validate()));
  const std::vector<float> z2{0.0f, 9.0f};
  EXPECT_FALSE((MovementJob{-0.1f, 1.0f, lanes, z2, speeds, order, distance, rate}.validate()));
  EXPECT_TRUE((MovementJob{0.1f, 1.0f, lanes, z2, speeds, order, distance, rate}.validate()));
}

// Two horses in separate lanes with different leg lengths: each walks at the clip's root speed
// times its own stride scale.
TEST(MovementSystem, SpeedFollowsStrideScale) {
  herd::Result<Simulation> sim = Simulation::create_builtin(SceneConfig{});
  ASSERT_TRUE(sim) << sim.error().message;
  const herd::anim::Skeleton& skeleton = sim->assets().skeleton;
  const float walk_speed = sim->assets().root_velocity.z;
  ASSERT_GT(walk_speed, 0.1f);

  herd::ecs::Registry registry;
  const float heights[] = {0.9f, 1.15f};
  std::vector<herd::ecs::entity> horses;
  for (std::uint32_t i = 0; i < 2; ++i) {
    const auto e = registry.create();
    SkinComponent skin;
    for (const char* bone : {"humerus_fl", "humerus_fr", "femur_hl", "femur_hr"}) {
      skin.modifier.scale_bone(bone, glm::vec3(heights[i]), true);
    }
    registry.emplace<SkinComponent>(e, std::move(skin));
    registry.emplace<Movement>(e, Movement{0.0f, i});
    registry.emplace<Transform>(e, Transform{{0.0f, 0.0f, -5.0f}, 0.0f});
    registry.emplace<AnimationComponent>(e, AnimationComponent{});
    horses.push_back(e);
  }
  SkinSystem skin_system(skeleton, walk_speed);
  ASSERT_TRUE(skin_system.update(registry));
  MovementSystem movement(SceneConfig{});
  const float dt = 1.0f / 30.0f;
  for (int f = 0; f < 90; ++f) movement.update(registry, dt);

  float walked[2];
  for (int i = 0; i < 2; ++i) {
    const SkinComponent& skin = registry.get<SkinComponent>(horses[i]);
    const Movement& m = registry.get<Movement>(horses[i]);
    EXPECT_FLOAT_EQ(m.speed, walk_speed * skin.locomotion.stride_scale);
    walked[i] = registry.get<Transform>(horses[i]).position.z + 5.0f;
    EXPECT_NEAR(walked[i], m.speed * 90.0f * dt, 1e-4f);
    EXPECT_FLOAT_EQ(registry.get<AnimationComponent>(horses[i]).rate, 1.0f);
  }
  const float ratio0 = registry.get<SkinComponent>(horses[0]).locomotion.stride_scale;
  const float ratio1 = registry.get<SkinComponent>(horses[1]).locomotion.stride_scale;
  EXPECT_LT(ratio0, 1.0f);
  EXPECT_GT(ratio1, 1.0f);
  EXPECT_NEAR(walked[1] / walked[0], ratio1 / ratio0, 1e-4f);
}

TEST(MovementSystem, WalksAlongTheHeading) {
  herd::ecs::Registry registry;
  const auto e = registry.create();
  registry.emplace<Transform>(e, Transform{{1.0f, 0.0f, 2.0f}, 1.5707963f});
  registry.emplace<Movement>(e, Movement{0.5f, 0});
  registry.emplace<AnimationComponent>(e, AnimationComponent{});
  MovementSystem movement(SceneConfig{});
  movement.update(registry, 2.0f);
  const Transform& t = registry.get<Transform>(e);
  EXPECT_NEAR(t.position.x, 2.0f, 1e-5f);
  EXPECT_NEAR(t.position.z, 2.0f, 1e-5f);
}

}  // namespace
