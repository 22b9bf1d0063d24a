#include "herd/systems/recycle_system.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "herd/ecs/registry.hpp"
#include "herd/systems/simulation.hpp"

namespace {

using namespace herd::systems;

TEST(RecycleJob, SendsHorsesPastTheEdgeBehindTheLastOfTheirLane) {
  // Lane 0: a horse at -4 stays; two past the edge. Lane 1: one past the edge, lane empty else.
  const std::vector<std::uint32_t> lanes{0, 0, 0, 1};
  const std::vector<float> z{-4.0f, 10.5f, 10.0f, 11.0f};
  const std::vector<std::uint64_t> serials{3, 1, 2, 0};
  std::vector<float> last(2);
  std::vector<Recycled> out(4);
  const RecycleJob job{-5.0f, 10.0f, 3.0f, 100, lanes, z, serials, last, out};
  ASSERT_EQ(job.run(), 3u);
  // Hand-out order: z descending.
  EXPECT_EQ(out[0].index, 3u);
  EXPECT_EQ(out[0].serial, 100u);
  EXPECT_FLOAT_EQ(out[0].z, -5.0f);  // empty lane: at the start
  EXPECT_EQ(out[1].index, 1u);
  EXPECT_EQ(out[1].serial, 101u);
  EXPECT_FLOAT_EQ(out[1].z, -7.0f);  // spacing behind the horse at -4
  EXPECT_EQ(out[2].index, 2u);
  EXPECT_EQ(out[2].serial, 102u);
  EXPECT_FLOAT_EQ(out[2].z, -10.0f);  // and behind the one just placed
}

TEST(RecycleJob, DoesNotDependOnInputOrder) {
  const std::vector<std::uint32_t> lanes{0, 1, 0, 1};
  const std::vector<float> z{12.0f, 12.0f, 13.0f, 0.0f};
  const std::vector<std::uint64_t> serials{5, 6, 7, 8};
  std::vector<float> last(2);
  std::vector<Recycled> out(4);
  ASSERT_EQ((RecycleJob{-12.0f, 12.0f, 3.0f, 9, lanes, z, serials, last, out}.run()), 3u);
  std::map<std::uint64_t, std::pair<std::uint64_t, float>> forward;  // old serial → (new, z)
  for (std::size_t k = 0; k < 3; ++k) forward[serials[out[k].index]] = {out[k].serial, out[k].z};

  const std::vector<std::uint32_t> lanes_r(lanes.rbegin(), lanes.rend());
  const std::vector<float> z_r(z.rbegin(), z.rend());
  const std::vector<std::uint64_t> serials_r(serials.rbegin(), serials.rend());
  ASSERT_EQ((RecycleJob{-12.0f, 12.0f, 3.0f, 9, lanes_r, z_r, serials_r, last, out}.run()), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(forward[serials_r[out[k].index]], std::make_pair(out[k].serial, out[k].z));
  }
}

TEST(RecycleJob, RejectsALaneOutOfRange) {
  const std::vector<std::uint32_t> lanes{2};
  const std::vector<float> z{20.0f};
  const std::vector<std::uint64_t> serials{0};
  std::vector<float> last(2);
  std::vector<Recycled> out(1);
  const RecycleJob job{-1.0f, 1.0f, 1.0f, 0, lanes, z, serials, last, out};
  EXPECT_FALSE(job.validate());
  EXPECT_EQ(job.run(), 0u);
}

// 20 horses over 2,000 frames: every horse that reaches the edge is re-rolled exactly once (a
// new horse number, the roll of that number's seed) and re-enters at the start spacing behind
// the horse ahead; no two horses of a lane ever come closer than the spacing.
TEST(RecycleSystem, EveryCrossingIsRerolledOnceAndReentersSpaced) {
  SceneConfig scene;
  scene.seed = 77;
  scene.start_z = -6.0f;
  scene.end_z = 6.0f;
  scene.lanes = 4;
  scene.spacing = 2.5f;
  herd::Result<Simulation> made = Simulation::create_builtin(scene);
  ASSERT_TRUE(made) << made.error().message;
  Simulation& sim = *made;
  herd::ecs::Registry registry;
  sim.spawn(registry, 20);
  const float dt = 0.1f;
  const Recipe recipe = builtin_recipe().value();

  std::map<herd::ecs::entity, int> recycles;
  std::set<std::uint64_t> serials_seen;
  registry.view<VariationComponent>().each(
      [&](auto, VariationComponent& v) { serials_seen.insert(v.serial); });
  ASSERT_EQ(serials_seen.size(), 20u);
  std::uint64_t expected_recycles = 0;
  for (int frame = 0; frame < 2000; ++frame) {
    std::map<herd::ecs::entity, std::uint64_t> before;  // serial before the step
    std::set<herd::ecs::entity> crossing;
    registry.view<Transform, VariationComponent>().each([&](auto e, Transform& t, VariationComponent& v) {
      before[e] = v.serial;
      if (t.position.z >= scene.end_z) crossing.insert(e);
    });
    ASSERT_TRUE(sim.step(registry, dt));
    expected_recycles += crossing.size();
    registry.view<Transform, Movement, VariationComponent, SkinComponent>().each(
        [&](auto e, Transform& t, Movement& m, VariationComponent& v, SkinComponent& s) {
          if (crossing.count(e) != 0) {
            ++recycles[e];
            EXPECT_NE(v.serial, before[e]);
            EXPECT_TRUE(serials_seen.insert(v.serial).second)
                << "horse number " << v.serial << " handed out twice";
            const HorseRoll roll = roll_horse(recipe, horse_seed(scene.seed, v.serial));
            EXPECT_EQ(v.seed, roll.seed);
            EXPECT_EQ(v.subsystem, roll.subsystem);
            EXPECT_EQ(s.shape.height, roll.shape.height);
            EXPECT_EQ(s.state, ComponentState::ready);  // the SkinSystem ran after the recycling
            // Re-entered at the start (or behind it), then walked one step at most.
            EXPECT_LE(t.position.z, scene.start_z + m.speed * dt + 1e-5f);
            EXPECT_EQ(t.position.x, lane_x(scene, m.lane));
          } else {
            EXPECT_EQ(v.serial, before[e]) << "a horse not at the edge was re-rolled";
            EXPECT_LT(t.position.z, scene.end_z + m.speed * dt + 1e-5f);
          }
        });
    // Spacing within each lane.
    std::map<std::uint32_t, std::vector<float>> lanes;
    registry.view<Transform, Movement>().each(
        [&](auto, Transform& t, Movement& m) { lanes[m.lane].push_back(t.position.z); });
    for (auto& [lane, zs] : lanes) {
      std::sort(zs.begin(), zs.end());
      for (std::size_t k = 1; k < zs.size(); ++k) {
        ASSERT_GE(zs[k] - zs[k - 1], scene.spacing - 1e-3f) << "lane " << lane << " frame " << frame;
      }
    }
  }
  EXPECT_EQ(sim.recycled(), expected_recycles);
  EXPECT_EQ(sim.next_serial(), 20u + expected_recycles);
  EXPECT_EQ(recycles.size(), 20u) << "every horse should have crossed at least once";
  for (const auto& [e, count] : recycles) EXPECT_GE(count, 1);
  EXPECT_GE(expected_recycles, 30u);
}

}  // namespace
