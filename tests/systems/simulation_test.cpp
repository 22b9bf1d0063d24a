#include "herd/systems/simulation.hpp"

#include <cmath>
#include <cstdio>
#include <set>

#include <gtest/gtest.h>

#include "../anim/walker_model.hpp"
#include "herd/anim/foot_lock.hpp"
#include "herd/anim/gltf.hpp"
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

namespace {

namespace anim = herd::anim;
using herd::Result;

// A scene long enough that nobody is recycled in the frames a sliding test walks.
SceneConfig long_scene() {
  SceneConfig scene;
  scene.seed = 7;
  scene.start_z = -60.0f;
  scene.end_z = 60.0f;
  scene.lanes = 2;
  scene.spacing = 5.0f;
  return scene;
}

// Steps `sim` for `seconds` at 60 frames a second and measures, from the palettes, how far each
// foot of each horse moves over the ground during each of its contacts (the phases the gait
// found): anim::contact_travel, the largest horizontal distance its most still point (a hoof's
// toe as the heel lifts) moves from where it touched down, over every contact seen whole. Also
// returns the number of such contacts.
std::pair<float, int> palette_sliding(Simulation& sim, herd::ecs::Registry& registry, float seconds) {
  const anim::Gait& gait = sim.assets().gait;
  std::vector<glm::mat4> binds;  // joint frames in the bind pose
  for (const glm::mat4& ib : sim.assets().skeleton.inverse_binds()) binds.push_back(glm::inverse(ib));
  struct Run {
    int contact = -1;               // index into the foot's contacts, -1 while in the air
    bool whole = false;             // began within the test
    std::vector<glm::mat4> frames;  // the foot joint's world matrix each frame of the contact
  };
  std::vector<Run> runs(sim.horses() * gait.feet.size());
  float worst = 0.0f;
  int contacts = 0;
  const int frames = static_cast<int>(std::lround(seconds * 60.0f));
  for (int frame = 0; frame < frames; ++frame) {
    EXPECT_TRUE(sim.step(registry, 1.0f / 60.0f));
    registry.view<AnimationComponent>().each([&](auto, AnimationComponent& a) {
      // The palette shows the baked frame nearest the phase.
      const int baked = frame_of_phase(a.phase, sim.assets().baked.num_frames());
      const float phase = static_cast<float>(baked) / static_cast<float>(sim.assets().baked.num_frames());
      for (std::size_t f = 0; f < gait.feet.size(); ++f) {
        const anim::Foot& foot = gait.feet[f];
        int in = -1;
        for (std::size_t c = 0; c < foot.contacts.size(); ++c) {
          const anim::Contact& k = foot.contacts[c];
          if (k.start <= k.end ? phase >= k.start && phase < k.end : phase >= k.start || phase < k.end) {
            in = static_cast<int>(c);
          }
        }
        Run& run = runs[a.slot * gait.feet.size() + f];
        const auto j = static_cast<std::size_t>(foot.joint);
        const glm::mat4 m = sim.palettes()[a.slot * sim.joints() + j] * binds[j];
        if (in != run.contact) {
          if (run.contact >= 0 && run.whole) {
            worst = std::max(worst, anim::contact_travel(run.frames, foot.pivot_reach));
            ++contacts;
          }
          run = Run{in, frame > 0, {m}};
        } else if (in >= 0) {
          run.frames.push_back(m);
        }
      }
    });
  }
  return {worst, contacts};
}

RollFunction plain_roll() {
  return [](std::uint64_t seed) {
    HorseRoll roll;
    roll.seed = seed;
    return roll;
  };
}

TEST(SimulationGait, TheHorsesHoovesStayPutInContact) {
  Simulation sim = Simulation::create_builtin(long_scene()).value();
  herd::ecs::Registry registry;
  sim.spawn(registry, 4);
  EXPECT_EQ(sim.assets().model_yaw, 0.0f);
  const auto [worst, contacts] = palette_sliding(sim, registry, 3.0f);
  EXPECT_GE(contacts, 16);
  EXPECT_LT(worst, 0.02f);  // metres, each horse on its own legs and stride
  std::printf("worst contact: %.4f m over %d contacts\n", worst, contacts);  // the README's figure
}

TEST(SimulationGait, AnInPlaceWalkerFacingAnyAxisWalksWithoutSliding) {
  for (const glm::vec3 forward :
       {glm::vec3(0.0f, 0.0f, 1.0f), glm::vec3(1.0f, 0.0f, 0.0f), glm::vec3(0.0f, 0.0f, -1.0f)}) {
    const herd::anim::Model model = herd::testing::walker_model({.forward = forward});
    // The walker's legs swing by translation, so a longer leg would not stride further: its shape
    // stays (the Fox below walks on rolled shapes).
    Result<Simulation> sim = Simulation::create(model.skeleton, model.clips[0], long_scene(), plain_roll());
    ASSERT_TRUE(sim) << sim.error().message;
    EXPECT_NEAR(sim->assets().walk_speed, herd::testing::walker_speed, 0.01f);
    EXPECT_EQ(sim->assets().root_velocity, glm::vec3(0.0f));
    herd::ecs::Registry registry;
    sim->spawn(registry, 4);
    const auto [worst, contacts] = palette_sliding(*sim, registry, 3.0f);
    SCOPED_TRACE(herd::anim::forward_name(forward));
    EXPECT_GE(contacts, 32);
    EXPECT_LT(worst, 0.02f);
    // The walkers go along +Z, whichever way the model faces.
    registry.view<Transform, Movement>().each([&](auto, Transform& t, Movement& m) {
      EXPECT_GT(m.speed, 0.4f);
      EXPECT_EQ(t.position.x, lane_x(sim->scene(), m.lane));
    });
  }
}

TEST(SimulationGait, ARecipesSpeedAndForwardWin) {
  const herd::anim::Model model = herd::testing::walker_model();
  Result<Simulation> fast =
      Simulation::create(model.skeleton, model.clips[0], long_scene(), plain_roll(), 130,
                         {.speed = 0.9f, .forward = std::nullopt, .ground = std::nullopt});
  ASSERT_TRUE(fast) << fast.error().message;
  EXPECT_EQ(fast->assets().walk_speed, 0.9f);
  // Told the walker faces -x (its feet then move across it, not back), it needs a speed too.
  Result<Simulation> turned =
      Simulation::create(model.skeleton, model.clips[0], long_scene(), plain_roll(), 130,
                         {.speed = 0.5f, .forward = glm::vec3(-1.0f, 0.0f, 0.0f), .ground = std::nullopt});
  ASSERT_TRUE(turned) << turned.error().message;
  EXPECT_NEAR(turned->assets().model_yaw, 1.5707964f, 1e-6f);
  EXPECT_EQ(turned->assets().walk_speed, 0.5f);
}

TEST(SimulationGait, AClipThatDoesNotWalkIsAnError) {
  herd::anim::Model model = herd::testing::walker_model();
  model.clips[0].name = "Idle";
  model.clips[0].channels.resize(1);
  for (std::size_t v = 0; v < model.clips[0].channels[0].values.size(); v += 3) {
    model.clips[0].channels[0].values[v + 2] = model.skeleton.joints[5].rest.translation.z;
  }
  const Result<Simulation> sim =
      Simulation::create(model.skeleton, model.clips[0], long_scene(), plain_roll());
  ASSERT_FALSE(sim);
  EXPECT_EQ(
      sim.error().message,
      "clip 'Idle': does not walk (its feet stay where they are); choose a walking clip or give the recipe a "
      "\"speed\"");
  const Result<Simulation> horse_speed = Simulation::create(
      herd::anim::build_horse_skeleton(),
      herd::anim::build_walk_clip(herd::anim::build_horse_skeleton()).value(), long_scene(), plain_roll(),
      130, {.speed = 1.0f, .forward = std::nullopt, .ground = std::nullopt});
  ASSERT_FALSE(horse_speed);
  EXPECT_EQ(horse_speed.error().message,
            "clip 'walk': speed: the horse's walk moves its root; a speed is for a clip in place");
}

#ifdef HERD_FOX_MODEL
TEST(SimulationGait, TheFoxWalksAtTheSpeedOfItsPawsWithoutSliding) {
  herd::anim::Model fox = herd::anim::load_gltf(HERD_FOX_MODEL).value();
  herd::anim::scale_model(fox, herd::anim::metres_per_unit(herd::anim::model_bounds(fox)));
  const auto walk =
      std::find_if(fox.clips.begin(), fox.clips.end(), [](const auto& c) { return c.name == "Walk"; });
  ASSERT_NE(walk, fox.clips.end());
  // The scenes hold the feet of an in-place walk on the ground before the herd walks it.
  const Result<herd::anim::WalkLock> lock =
      herd::anim::lock_walk(fox, static_cast<std::size_t>(walk - fox.clips.begin()));
  ASSERT_TRUE(lock) << lock.error().message;
  EXPECT_TRUE(lock->locked);
  // The shipped fox recipe rolls each fox its own height, weight and tail.
  Result<Recipe> recipe = load_recipe(HERD_RECIPES_DIR "/fox.json");
  ASSERT_TRUE(recipe) << recipe.error().message;
  Result<Simulation> sim =
      Simulation::create(fox.skeleton, *walk, long_scene(), recipe_roller(std::move(*recipe)), 130,
                         {.speed = lock->speed, .forward = std::nullopt, .ground = std::nullopt});
  ASSERT_TRUE(sim) << sim.error().message;
  EXPECT_GT(sim->assets().walk_speed, 1.0f);
  EXPECT_LT(sim->assets().walk_speed, 1.35f);
  herd::ecs::Registry registry;
  sim->spawn(registry, 2);
  const auto [worst, contacts] = palette_sliding(*sim, registry, 3.0f);
  EXPECT_GE(contacts, 16);
  // The Fox's own clip moves a planted paw unevenly (its keys stop and start): 5.8 cm at worst
  // as authored. Locked, each fox on its own rolled legs keeps its paws within 2 cm.
  EXPECT_LT(lock->sliding_after, 0.01f);
  EXPECT_LT(worst, 0.02f);
  std::printf("worst contact: %.4f m over %d contacts\n", worst, contacts);  // the README's figure
}
#endif

}  // namespace
