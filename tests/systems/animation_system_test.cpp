#include "herd/systems/animation_system.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "herd/anim/horse.hpp"
#include "herd/anim/horse_walk.hpp"
#include "herd/anim/local_to_model_job.hpp"
#include "herd/anim/sampling_job.hpp"
#include "herd/anim/skinning_palette_job.hpp"
#include "herd/ecs/registry.hpp"
#include "herd/systems/skin_system.hpp"

namespace {

using namespace herd::systems;
namespace anim = herd::anim;

TEST(PhaseJob, AdvancesByRateOverDurationAndLoops) {
  std::vector<float> phases{0.0f, 0.9f, 0.5f};
  const std::vector<float> rates{1.0f, 1.0f, 0.5f};
  ASSERT_TRUE((PhaseJob{0.4f, 2.0f, rates, phases}.run()));
  EXPECT_FLOAT_EQ(phases[0], 0.2f);
  EXPECT_NEAR(phases[1], 0.1f, 1e-6f);
  EXPECT_FLOAT_EQ(phases[2], 0.6f);
  EXPECT_FALSE((PhaseJob{0.1f, 0.0f, rates, phases}.validate()));
  std::vector<float> short_phases{0.0f};
  EXPECT_FALSE((PhaseJob{0.1f, 1.0f, rates, short_phases}.validate()));
}

TEST(FrameOfPhase, IsTheNearestFrameLooping) {
  EXPECT_EQ(frame_of_phase(0.0f, 130), 0);
  EXPECT_EQ(frame_of_phase(0.5f, 130), 65);
  EXPECT_EQ(frame_of_phase(1.4f / 130.0f, 130), 1);
  EXPECT_EQ(frame_of_phase(0.999f, 130), 0);
}

// The shared assets and one horse of each shape used below.
struct Fixture {
  anim::RawSkeleton raw = anim::build_horse_skeleton();
  anim::Skeleton skeleton = anim::build_skeleton(raw).value();
  anim::Clip clip = anim::build_clip(anim::build_walk_clip(raw).value(), skeleton).value();
  anim::BakedClip baked = anim::bake_clip(clip, skeleton, anim::walk_frames).value();
  glm::vec3 velocity = anim::root_velocity(clip, 0);
};

anim::SkeletonModifier shape(float height, float weight) {
  anim::SkeletonModifier m;
  for (const char* bone : {"humerus_fl", "humerus_fr", "femur_hl", "femur_hr"}) {
    m.scale_bone(bone, glm::vec3(height), true);
    m.scale_bone(bone, {weight, 1.0f, 1.0f}, false);
  }
  m.scale_bone("belly", {weight, weight, 1.0f}, false);
  return m;
}

// Each horse's palette equals the generic anim jobs' (sample at the frame's time on the horse's
// own rest pose, apply_locomotion, local-to-model with the world matrix as root, palette).
TEST(AnimationSystem, PalettesEqualTheAnimJobs) {
  const Fixture fx;
  herd::ecs::Registry registry;
  struct Horse {
    float height, weight, phase, rate, heading;
    glm::vec3 position;
  };
  const Horse horses[] = {{1.0f, 1.0f, 0.0f, 1.0f, 0.0f, {0.0f, 0.0f, 0.0f}},
                          {1.1f, 1.2f, 0.3f, 1.0f, 0.0f, {2.5f, 0.0f, -4.0f}},
                          {0.92f, 1.05f, 0.77f, 0.6f, 0.7f, {-2.5f, 0.0f, 3.0f}}};
  std::vector<herd::ecs::entity> entities;
  for (std::uint32_t i = 0; i < 3; ++i) {
    const auto e = registry.create();
    SkinComponent skin;
    skin.modifier = shape(horses[i].height, horses[i].weight);
    registry.emplace<SkinComponent>(e, std::move(skin));
    registry.emplace<Movement>(e, Movement{});
    // Slots in reverse order, so slot and creation order differ.
    registry.emplace<AnimationComponent>(e, AnimationComponent{0, horses[i].phase, horses[i].rate, 2 - i});
    registry.emplace<Transform>(e, Transform{horses[i].position, horses[i].heading});
    entities.push_back(e);
  }
  SkinSystem skin_system(fx.skeleton, fx.velocity.z);
  ASSERT_TRUE(skin_system.update(registry));
  AnimationSystem system(fx.skeleton, fx.baked, fx.velocity);
  ASSERT_EQ(system.joints(), 48u);
  std::vector<glm::mat4> palettes(3 * 48, glm::mat4(0.0f));
  const float dt = 1.0f / 30.0f;
  for (int step = 0; step < 7; ++step) {
    system.update(registry, dt, palettes);
    for (std::uint32_t i = 0; i < 3; ++i) {
      const AnimationComponent& a = registry.get<AnimationComponent>(entities[i]);
      const float expected_phase =
          std::fmod(horses[i].phase + (step + 1) * dt * horses[i].rate / fx.clip.duration(), 1.0f);
      ASSERT_NEAR(a.phase, expected_phase, 1e-5f);
      const int frame = frame_of_phase(a.phase, anim::walk_frames);
      const float time = static_cast<float>(frame) * fx.clip.duration() / anim::walk_frames;

      std::vector<anim::Transform> rest =
          shape(horses[i].height, horses[i].weight).apply(fx.skeleton).value();
      const anim::Locomotion loco = anim::compute_locomotion(fx.skeleton, rest).value();
      std::vector<anim::Transform> local(48);
      anim::SamplingJob sampling;
      sampling.clip = &fx.clip;
      sampling.time = time;
      sampling.rest = rest;
      sampling.reference = fx.skeleton.rest_pose();
      sampling.output = local;
      ASSERT_TRUE(sampling.run());
      anim::apply_locomotion(loco, local);
      const glm::vec3 drift = fx.velocity * loco.stride_scale * time;
      const glm::mat4 world = glm::translate(glm::mat4(1.0f), horses[i].position) *
                              glm::rotate(glm::mat4(1.0f), horses[i].heading, glm::vec3(0.0f, 1.0f, 0.0f)) *
                              glm::translate(glm::mat4(1.0f), -drift);
      std::vector<glm::mat4> model(48), expected(48);
      anim::LocalToModelJob l2m{fx.skeleton.parents(), local, world, model};
      ASSERT_TRUE(l2m.run());
      ASSERT_TRUE((anim::SkinningPaletteJob{model, fx.skeleton.inverse_binds(), expected}.run()));
      for (std::size_t j = 0; j < 48; ++j) {
        const glm::mat4& got = palettes[(2 - i) * 48 + j];
        for (int c = 0; c < 4; ++c) {
          for (int r = 0; r < 4; ++r) {
            ASSERT_NEAR(got[c][r], expected[j][c][r], 2e-4f)
                << "horse " << i << " joint " << j << " step " << step;
          }
        }
      }
    }
  }
}

// The clip's forward root motion is taken out: a horse that stays put keeps its root in place
// over a whole cycle (in the clip it moves a stride), and the pose wraps without a jump.
TEST(AnimationSystem, CancelsTheRootDrift) {
  const Fixture fx;
  herd::ecs::Registry registry;
  const auto e = registry.create();
  registry.emplace<SkinComponent>(e, SkinComponent{});
  registry.emplace<Movement>(e, Movement{});
  registry.emplace<AnimationComponent>(e, AnimationComponent{});
  registry.emplace<Transform>(e, Transform{{0.0f, 0.0f, 1.0f}, 0.0f});
  SkinSystem skin_system(fx.skeleton, fx.velocity.z);
  ASSERT_TRUE(skin_system.update(registry));
  AnimationSystem system(fx.skeleton, fx.baked, fx.velocity);
  std::vector<glm::mat4> palette(48);
  const glm::vec4 root_bind(fx.skeleton.rest_pose()[0].translation, 1.0f);
  float lowest = 1e9f, highest = -1e9f;
  for (int f = 0; f < 2 * anim::walk_frames; ++f) {
    system.update(registry, fx.clip.duration() / anim::walk_frames, palette);
    const glm::vec4 root = palette[0] * root_bind;
    lowest = std::min(lowest, root.z);
    highest = std::max(highest, root.z);
  }
  const float stride = fx.velocity.z * fx.clip.duration();
  ASSERT_GT(stride, 0.5f);
  EXPECT_LT(highest - lowest, 1e-3f) << "root z ranged over " << lowest << ".." << highest;
  EXPECT_NEAR(lowest, 1.0f + root_bind.z, 1e-3f);
}

TEST(AnimationSystem, SkipsHorsesWhoseShapeIsPending) {
  const Fixture fx;
  herd::ecs::Registry registry;
  const auto e = registry.create();
  registry.emplace<SkinComponent>(e, SkinComponent{});
  registry.emplace<AnimationComponent>(e, AnimationComponent{0, 0.25f, 1.0f, 0});
  registry.emplace<Transform>(e, Transform{});
  AnimationSystem system(fx.skeleton, fx.baked, fx.velocity);
  std::vector<glm::mat4> palette(48, glm::mat4(0.0f));
  system.update(registry, 0.1f, palette);
  EXPECT_EQ(registry.get<AnimationComponent>(e).phase, 0.25f);
  EXPECT_EQ(palette[5], glm::mat4(0.0f));
}

TEST(HerdPaletteJob, RejectsASlotBeyondTheBuffer) {
  const Fixture fx;
  const std::vector<glm::vec3> t(48), s(48, glm::vec3(1.0f));
  const anim::Locomotion loco;
  const PaletteInstance instance{0, t, s, &loco, Transform{}, 1};
  std::vector<glm::mat4> model(48), palettes(48);
  const HerdPaletteJob job{&fx.baked,
                           fx.skeleton.parents(),
                           fx.skeleton.inverse_binds(),
                           fx.velocity,
                           std::span<const PaletteInstance>(&instance, 1),
                           model,
                           palettes};
  EXPECT_FALSE(job.validate());
  EXPECT_FALSE(job.run());
  palettes.resize(96);
  const HerdPaletteJob fits{&fx.baked,
                            fx.skeleton.parents(),
                            fx.skeleton.inverse_binds(),
                            fx.velocity,
                            std::span<const PaletteInstance>(&instance, 1),
                            model,
                            palettes};
  EXPECT_TRUE(fits.run());
}

}  // namespace

// With pose culling, horses out of the view get no palette (but their roots) and are marked
// unposed; their phases advance all the same, and one that walks into the view has this frame's
// pose, the same as a system that poses everyone.
TEST(AnimationSystem, PoseCullingPosesOnlyTheHorsesInView) {
  const Fixture fx;
  herd::ecs::Registry registry;
  const std::vector<glm::vec3> places = {{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 60.0f}, {0.0f, 0.0f, -3.0f}};
  std::vector<herd::ecs::entity> entities;
  for (std::uint32_t i = 0; i < places.size(); ++i) {
    const auto e = registry.create();
    registry.emplace<SkinComponent>(e, SkinComponent{});
    registry.emplace<Movement>(e, Movement{});
    registry.emplace<AnimationComponent>(e, AnimationComponent{0, 0.1f * static_cast<float>(i), 1.0f, i});
    registry.emplace<Transform>(e, Transform{places[i], 0.0f});
    entities.push_back(e);
  }
  SkinSystem skin_system(fx.skeleton, fx.velocity.z);
  ASSERT_TRUE(skin_system.update(registry));
  AnimationSystem all(fx.skeleton, fx.baked, fx.velocity);
  AnimationSystem culling(fx.skeleton, fx.baked, fx.velocity);
  // Looking from +X at the origin, about 10 m wide: the horse 60 m down the lane is out of view.
  const glm::mat4 view =
      glm::lookAt(glm::vec3(12.0f, 1.5f, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f), glm::vec3(0, 1, 0));
  const glm::mat4 projection = glm::perspective(glm::radians(40.0f), 16.0f / 9.0f, 0.1f, 200.0f);
  const anim::RootBound bound{{0.0f, 0.0f, 0.0f}, 1.6f};
  culling.set_pose_culling(PoseCulling{projection * view, bound});
  const glm::mat4 untouched(7.0f);
  std::vector<glm::mat4> expected(3 * 48), got(3 * 48, untouched);
  herd::ecs::Registry copy;  // the same horses for the system that poses all
  for (std::uint32_t i = 0; i < places.size(); ++i) {
    const auto e = copy.create();
    copy.emplace<SkinComponent>(e, registry.get<SkinComponent>(entities[i]));
    copy.emplace<AnimationComponent>(e, registry.get<AnimationComponent>(entities[i]));
    copy.emplace<Transform>(e, places[i]);
  }
  const float dt = 1.0f / 30.0f;
  all.update(copy, dt, expected);
  culling.update(registry, dt, got);
  ASSERT_EQ(culling.unposed().size(), 3u);
  EXPECT_EQ(culling.unposed()[0], 0);
  EXPECT_EQ(culling.unposed()[1], 1);
  EXPECT_EQ(culling.unposed()[2], 0);
  EXPECT_TRUE(all.unposed()[1] == 0);
  for (std::size_t j = 0; j < 48; ++j) {
    EXPECT_EQ(got[0 * 48 + j], expected[0 * 48 + j]) << j;
    EXPECT_EQ(got[2 * 48 + j], expected[2 * 48 + j]) << j;
    // The culled horse: its root placed, the rest not computed.
    EXPECT_EQ(got[1 * 48 + j], j == 0 ? expected[48] : untouched) << j;
  }
  EXPECT_EQ(registry.get<AnimationComponent>(entities[1]).phase,
            copy.get<AnimationComponent>(entities[1]).phase);

  // It walks into the view: posed on that very frame, as the system that poses all has it.
  registry.get<Transform>(entities[1]).position = {0.0f, 0.0f, 2.0f};
  copy.get<Transform>(entities[1]).position = {0.0f, 0.0f, 2.0f};
  all.update(copy, dt, expected);
  culling.update(registry, dt, got);
  EXPECT_EQ(culling.unposed()[1], 0);
  for (std::size_t j = 0; j < 48; ++j) EXPECT_EQ(got[48 + j], expected[48 + j]) << j;

  // Without culling again, everyone is posed.
  culling.set_pose_culling(std::nullopt);
  registry.get<Transform>(entities[1]).position = places[1];
  culling.update(registry, dt, got);
  EXPECT_EQ(culling.unposed()[1], 0);
}
