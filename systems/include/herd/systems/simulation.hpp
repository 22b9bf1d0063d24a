#pragma once
// The herd's simulation as one object: the shared assets (skeleton, walk clip baked once), the
// scene and the run's HorseRoller (the roll function and the scene's seed), and the systems run in order for
// a frame on any registry that models herd::ecs::RegistryFor. The palettes of all horses live in one buffer
// it owns.
//
// A frame: RecycleSystem (horses past the edge become new horses) → SkinSystem (new shapes) →
// MovementSystem → AnimationSystem (phases and palettes). The VariationSystem and RenderSystem
// slot in after the recycling and at the end.
// They need a GL context and are the caller's (variation_system.hpp, render_system.hpp): after
// step(), VariationSystem::update(registry, next_serial()) (new coats, the next serials' made
// ahead, so a horse recycled in this step gets its coat now), then RenderSystem::draw(registry,
// palettes(), ...).

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "herd/anim/baked_clip.hpp"
#include "herd/anim/clip.hpp"
#include "herd/anim/gait.hpp"
#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"
#include "herd/anim/skeleton.hpp"
#include "herd/ecs/concept.hpp"
#include "herd/systems/animation_system.hpp"
#include "herd/systems/components.hpp"
#include "herd/systems/horse_roller.hpp"
#include "herd/systems/movement_system.hpp"
#include "herd/systems/recipe.hpp"
#include "herd/systems/recycle_system.hpp"
#include "herd/systems/scene_config.hpp"
#include "herd/systems/skin_system.hpp"

namespace herd::systems {

/// What the caller knows better than the clip about how the model walks (a recipe's "speed" and
/// "forward", the ground found from its mesh).
struct WalkOptions {
  std::optional<float> speed;        ///< m/s for a clip that walks in place, else the one its feet give
  std::optional<glm::vec3> forward;  ///< the model's forward axis (anim::parse_forward), else found
  std::optional<float> ground;       ///< the model's ground height (anim::analyse_gait on the model)
};

/// The immutable assets every horse shares.
struct SimulationAssets {
  anim::Skeleton skeleton;
  anim::Clip clip;
  anim::BakedClip baked;
  glm::vec3 root_velocity{0.0f};  ///< the clip's mean root velocity (m/s); zero when it walks in place
  float walk_speed = 0.0f;        ///< m/s along the forward axis at stride scale 1
  float model_yaw = 0.0f;         ///< radians about +Y turning the model's forward axis onto +Z
  anim::Gait gait;                ///< the clip's gait (anim::analyse_gait), options applied
};

/// Owns the assets, the scene, the horse roller and the systems; runs a frame.
class Simulation {
 public:
  /// Builds the assets from a skeleton and its walk clip (baked at `baked_frames` frames a
  /// cycle); horse n is roll(horse_seed(scene.seed, n)) (roller()). A skeleton with the horse
  /// contract's legs walks its root motion along +Z; any other walks as anim::analyse_gait finds
  /// (root motion, or in place at the ground speed of its feet or `options.speed`), turned so its
  /// forward axis is the scene's +Z. Error when the skeleton or clip is invalid, the scene is
  /// (start_z >= end_z, no lanes, spacing <= 0), the horse's clip does not move its root forward
  /// or another model's clip does not walk.
  [[nodiscard]] static Result<Simulation> create(const anim::RawSkeleton& skeleton, const anim::RawClip& walk,
                                                 const SceneConfig& scene, RollFunction roll,
                                                 int baked_frames = 130, const WalkOptions& options = {});

  /// The built-in horse's skeleton and walk with the built-in recipe.
  [[nodiscard]] static Result<Simulation> create_builtin(const SceneConfig& scene);

  /// Adds `count` horses (numbers next_serial()..), spread over the lanes front to back,
  /// `spacing` or more apart, the first ones nearest the edge. Their shapes are made on the next
  /// step().
  template <class R>
  requires ecs::RegistryFor<R, VariationComponent, SkinComponent, AnimationComponent, Transform, Movement>
  void spawn(R& registry, std::size_t count) {
    const std::uint32_t lanes = scene_.lanes;
    const std::size_t per_lane = (count + lanes - 1) / lanes;
    const float length = scene_.end_z - scene_.start_z;
    const float gap = std::max(scene_.spacing, length / static_cast<float>(per_lane == 0 ? 1 : per_lane));
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint64_t serial = recycle_.next_serial();
      const auto lane = static_cast<std::uint32_t>(i % lanes);
      const auto rank = static_cast<float>(i / lanes);
      // Lanes are staggered by a fraction of the gap so they do not march in step.
      const float z =
          scene_.end_z - (rank + 0.5f) * gap - static_cast<float>(lane) * gap / static_cast<float>(lanes);
      const auto e = registry.create();
      VariationComponent variation;
      SkinComponent skin;
      assign_roll(roller_.roll(serial), serial, variation, skin);
      const std::uint64_t phase_bits = mix64(roller_.seed(serial)) >> 40;  // 24 bits
      AnimationComponent animation{0, static_cast<float>(phase_bits) * 0x1p-24f, 1.0f,
                                   static_cast<std::uint32_t>(slots_)};
      registry.template emplace<VariationComponent>(e, std::move(variation));
      registry.template emplace<SkinComponent>(e, std::move(skin));
      registry.template emplace<AnimationComponent>(e, animation);
      registry.template emplace<Transform>(e, Transform{{lane_x(scene_, lane), 0.0f, z}, 0.0f});
      registry.template emplace<Movement>(e, Movement{0.0f, lane});
      recycle_.skip_serial();
      ++slots_;
    }
    palettes_.resize(slots_ * animation_.joints());
  }

  /// Runs one frame of `dt` seconds. The error is the SkinSystem's (a shape that could not be
  /// made; those horses keep the modelled shape); the frame is complete either way.
  template <class R>
  requires ecs::RegistryFor<R, VariationComponent, SkinComponent, AnimationComponent, Transform, Movement>
      Status step(R& registry, float dt) {
    recycle_.update(registry);
    Status status = skin_.update(registry);
    movement_.update(registry, dt);
    const auto posing = std::chrono::steady_clock::now();
    animation_.update(registry, dt, palettes_);
    palettes_ms_ =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - posing).count();
    ++frames_;
    return status;
  }

  /// All horses' palettes: joints() matrices per slot (AnimationComponent::slot), world space.
  [[nodiscard]] std::span<const glm::mat4> palettes() const { return palettes_; }
  /// From the next step on, poses only the horses `culling` sees (AnimationSystem); nullopt: all.
  void set_pose_culling(std::optional<PoseCulling> culling) { animation_.set_pose_culling(culling); }
  /// Per slot: 1 when the last step left the horse unposed, outside the view (its palette is
  /// stale but for the root; RenderSystem::draw culls it).
  [[nodiscard]] std::span<const std::uint8_t> unposed() const { return animation_.unposed(); }
  /// Matrices per slot.
  [[nodiscard]] std::size_t joints() const { return animation_.joints(); }
  /// Horses spawned (= palette slots).
  [[nodiscard]] std::size_t horses() const { return slots_; }
  /// Frames stepped.
  [[nodiscard]] std::uint64_t frames() const { return frames_; }
  /// Milliseconds the last step spent on the phases and palettes (AnimationSystem).
  [[nodiscard]] double palettes_ms() const { return palettes_ms_; }
  /// Horses recycled so far.
  [[nodiscard]] std::uint64_t recycled() const { return recycle_.recycled(); }
  /// The number the next new horse gets.
  [[nodiscard]] std::uint64_t next_serial() const { return recycle_.next_serial(); }
  /// The scene.
  [[nodiscard]] const SceneConfig& scene() const { return scene_; }
  /// The shared assets.
  [[nodiscard]] const SimulationAssets& assets() const { return *assets_; }
  /// The run's horses: the roll function and the scene's seed (for a VariationSystem).
  [[nodiscard]] const HorseRoller& roller() const { return roller_; }

 private:
  Simulation(std::unique_ptr<const SimulationAssets> assets, const SceneConfig& scene, RollFunction roll);

  // On the heap so the systems' pointers into it survive moving the Simulation.
  std::unique_ptr<const SimulationAssets> assets_;
  SceneConfig scene_;
  HorseRoller roller_;
  RecycleSystem recycle_;
  SkinSystem skin_;
  MovementSystem movement_;
  AnimationSystem animation_;
  std::vector<glm::mat4> palettes_;
  std::size_t slots_ = 0;
  std::uint64_t frames_ = 0;
  double palettes_ms_ = 0.0;
};

}  // namespace herd::systems
