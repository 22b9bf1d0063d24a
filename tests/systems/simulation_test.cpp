#include "herd/systems/simulation.hpp"

#include <set>

#include <gtest/gtest.h>

#include "herd/anim/horse.hpp"
#include "herd/anim/horse_walk.hpp"
#include "herd/ecs/registry.hpp"
#include "simulation_state.hpp"

namespace {

using namespace herd::systems;

SceneConfig small_scene(std::uint64_t seed) {
  SceneConfig scene;
  scene.seed = seed;
  scene.start_z = -5.0f;
  scene.end_z = 5.0f;
  scene.lanes = 3;
  scene.spacing = 2.5f;
  return scene;
}

// N frames of a 12-horse parade with recycling; returns the state hash and the horse numbers'
// subsystems seen.
struct RunResult {
  std::uint64_t hash = 0;
  std::uint64_t recycled = 0;
  std::vector<std::size_t> subsystems;  // per slot at the end
};

RunResult run(std::uint64_t seed, int frames) {
  Simulation sim = Simulation::create_builtin(small_scene(seed)).value();
  herd::ecs::Registry registry;
  sim.spawn(registry, 12);
  for (int f = 0; f < frames; ++f) EXPECT_TRUE(sim.step(registry, 0.1f));
  RunResult r;
  r.hash = test_state::state_hash(registry, sim);
  r.recycled = sim.recycled();
  for (const auto& s : test_state::horse_states(registry, sim)) r.subsystems.push_back(s.subsystem);
  return r;
}

TEST(Simulation, TheSameSeedGivesTheSameStateTwice) {
  const RunResult a = run(2024, 600);
  const RunResult b = run(2024, 600);
  EXPECT_GT(a.recycled, 0u);
  EXPECT_EQ(a.hash, b.hash);
  EXPECT_EQ(a.recycled, b.recycled);
}

TEST(Simulation, DifferentSeedsDiffer) {
  const RunResult a = run(1, 600);
  const RunResult b = run(2, 600);
  EXPECT_NE(a.hash, b.hash);
  EXPECT_NE(a.subsystems, b.subsystems);
}

TEST(Simulation, SpawnPlacesHorsesSpacedInTheirLanes) {
  Simulation sim = Simulation::create_builtin(small_scene(5)).value();
  herd::ecs::Registry registry;
  sim.spawn(registry, 9);
  EXPECT_EQ(sim.horses(), 9u);
  EXPECT_EQ(sim.next_serial(), 9u);
  EXPECT_EQ(sim.palettes().size(), 9u * 48u);
  std::set<std::uint32_t> slots;
  registry.view<Transform, Movement, AnimationComponent, VariationComponent>().each(
      [&](auto, Transform& t, Movement& m, AnimationComponent& a, VariationComponent& v) {
        slots.insert(a.slot);
        EXPECT_LT(t.position.z, sim.scene().end_z);
        EXPECT_EQ(t.position.x, lane_x(sim.scene(), m.lane));
        EXPECT_EQ(v.seed, horse_seed(5, v.serial));
        EXPECT_EQ(v.state, ComponentState::pending);
      });
  EXPECT_EQ(slots.size(), 9u);
  // After a step every horse has its shape, a speed and a palette.
  ASSERT_TRUE(sim.step(registry, 0.0f));
  registry.view<SkinComponent, Movement>().each([&](auto, SkinComponent& s, Movement& m) {
    EXPECT_EQ(s.state, ComponentState::ready);
    EXPECT_NEAR(m.speed, sim.assets().root_velocity.z * s.locomotion.stride_scale, 1e-6f);
  });
  for (const glm::mat4& m : sim.palettes()) EXPECT_EQ(m[3][3], 1.0f);
}

TEST(Simulation, RejectsABadScene) {
  const herd::anim::RawSkeleton skeleton = herd::anim::build_horse_skeleton();
  const herd::anim::RawClip walk = herd::anim::build_walk_clip(skeleton).value();
  const RollFunction roll = [](std::uint64_t seed) { return HorseRoll{seed, 0, "plain", {}, {}, {}, {}}; };
  SceneConfig scene;
  scene.end_z = scene.start_z;
  EXPECT_FALSE(Simulation::create(skeleton, walk, scene, roll));
  scene = SceneConfig{};
  scene.lanes = 0;
  EXPECT_FALSE(Simulation::create(skeleton, walk, scene, roll));
  scene = SceneConfig{};
  scene.spacing = 0.0f;
  EXPECT_FALSE(Simulation::create(skeleton, walk, scene, roll));
  EXPECT_FALSE(Simulation::create(skeleton, walk, SceneConfig{}, RollFunction{}));
  herd::anim::RawClip still = walk;
  still.channels.clear();
  EXPECT_FALSE(Simulation::create(skeleton, still, SceneConfig{}, roll));
  EXPECT_TRUE(Simulation::create(skeleton, walk, SceneConfig{}, roll));
}

}  // namespace
