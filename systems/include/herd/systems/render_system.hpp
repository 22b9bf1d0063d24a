#pragma once
// Drawing the herd (issue 5 §4): a thin system over render::CrowdRenderer. Every horse is one
// instance of one instanced draw (CrowdRenderer::draw, called once a frame), its palette taken
// from the simulation's palette buffer at its AnimationComponent::slot (already world space, so
// the instance transforms are identity) and its coat from its layer of the renderer's texture
// array.
//
// Layers: slot s uses layer s + 1 while s + 1 < layer_count(), else the base layer 0 (the model's
// own coat). A ready horse with a texture has it copied into its layer (CrowdRenderer::set_layer)
// and then ADOPTED: the handle goes back to the ResourceManager at once and
// VariationComponent::texture becomes {} (the state stays ready), so a live horse costs one layer
// and the released target is the pool hit of the next generation. The system remembers per layer
// which serial's coat it shows. Per frame, a horse shows:
//   ready, its layer shows its serial      → its layer
//   ready, otherwise (no coat: enabled == false, a failed generation, beyond the capacity) → 0
//   pending (its new coat is not made yet) → what its layer holds (off screen anyway: recycled
//                                            horses restart behind the scene edge), 0 if nothing
// Horses beyond the capacity have their ready textures released too (they show layer 0).
//
// Levels of detail and culling (issue 17 §2), once set_level_of_detail() is given the model's
// levels and bound: each frame a LodJob takes every horse's bounding sphere (the model's bound
// over the walk, anim::clip_bound, placed by its root joint's palette) and the camera; a horse
// outside the view is not drawn (no palette upload, no vertex work), the others draw the level
// the job chose, with its hysteresis kept per slot (a recycled horse starts afresh).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "herd/anim/result.hpp"
#include "herd/ecs/concept.hpp"
#include "herd/render/crowd_renderer.hpp"
#include "herd/render/resource_manager.hpp"
#include "herd/systems/components.hpp"
#include "herd/systems/lod_job.hpp"

namespace herd::systems {

/// One horse as RenderSystem::draw_instances reads it.
struct RenderInstance {
  std::uint32_t slot = 0;                   ///< its palette slot (AnimationComponent::slot)
  VariationComponent* variation = nullptr;  ///< its coat; a ready texture is adopted (see above)
};

/// Counters: the last frame's and over the system's life.
struct RenderStats {
  std::uint64_t frames = 0;                  ///< draw() calls
  std::uint64_t copies = 0;                  ///< textures copied into layers (and adopted), all frames
  std::uint64_t copy_failures = 0;           ///< textures that could not be copied (released; base coat)
  std::size_t instances = 0;                 ///< horses in the last frame
  std::size_t layers_in_use = 0;             ///< horses of the last frame shown on a layer other than 0
  std::size_t culled = 0;                    ///< horses of the last frame outside the view, not drawn
  std::vector<std::size_t> drawn_per_level;  ///< horses of the last frame drawn at each level
  double select_ms = 0.0;                    ///< the last frame's coat adoption, culling and level choice
  double submit_ms = 0.0;                    ///< the last frame's CrowdRenderer::draw (the CPU's side)
};

/// What RenderSystem needs to choose levels and cull (set_level_of_detail()).
struct LevelOfDetail {
  std::vector<float> level_errors;  ///< anim::level_errors(model): metres, finest first
  glm::vec3 bound_centre{0.0f};     ///< anim::clip_bound(...): in the root palette's space
  float bound_radius = 0.0f;
  float error_px = 1.0f;  ///< the most pixels a level's error may cover (--lod-error)
  bool select = true;     ///< false: every horse draws level 0 (--no-lod)
  bool cull = true;       ///< false: every horse is drawn (--no-cull)
};

/// Draws every horse with one instanced draw (VariationComponent, AnimationComponent).
class RenderSystem {
 public:
  /// A system drawing through `renderer`; `resources` holds the textures it adopts. Both must
  /// outlive it, and the GL context must be current whenever it draws.
  RenderSystem(render::CrowdRenderer& renderer, render::ResourceManager& resources);

  /// Draws the frame into `target`: sky, ground and every horse. `palettes` holds
  /// CrowdRenderer::joint_count() matrices per slot (Simulation::palettes()); `unposed` (may be
  /// empty) marks per slot the horses whose palettes were left out this frame
  /// (Simulation::unposed(), pose culling): they are culled too. An Error when a slot lies beyond
  /// `palettes`, a texture could not be copied (that horse shows layer 0), or the renderer refused
  /// the frame (nothing drawn).
  template <class R>
  requires ecs::RegistryFor<R, VariationComponent, AnimationComponent> Status
  draw(R& registry, std::span<const glm::mat4> palettes, const render::FrameTarget& target,
       const render::Camera& camera, const render::Light& light, std::span<const std::uint8_t> unposed = {}) {
    instances_.clear();
    registry.template view<VariationComponent, AnimationComponent>().each(
        [this](auto, VariationComponent& v, AnimationComponent& a) {
          instances_.push_back({a.slot, &v});
        });
    return draw_instances(instances_, palettes, target, camera, light, unposed);
  }

  /// draw()'s work on `instances` (any order, distinct slots), for callers that keep their
  /// components elsewhere.
  Status draw_instances(std::span<const RenderInstance> instances, std::span<const glm::mat4> palettes,
                        const render::FrameTarget& target, const render::Camera& camera,
                        const render::Light& light, std::span<const std::uint8_t> unposed = {});

  /// Chooses levels and culls from now on (see above). An Error, and nothing changed, for
  /// errors that do not match the renderer's level_count(), a bound radius that is not positive,
  /// or an error_px that is not.
  Status set_level_of_detail(LevelOfDetail settings);

  /// The layer slot `slot` uses when its layer shows a coat (0 beyond the capacity).
  [[nodiscard]] std::uint32_t layer_of_slot(std::uint32_t slot) const;
  /// The serial whose coat `layer` shows (none for the base layer, an unused or failed one).
  [[nodiscard]] std::optional<std::uint64_t> layer_serial(std::uint32_t layer) const;
  /// The layers each instance of the last frame used, in slot order.
  [[nodiscard]] std::span<const std::uint32_t> last_layers() const { return layers_; }
  /// Counters.
  [[nodiscard]] const RenderStats& stats() const { return stats_; }

 private:
  render::CrowdRenderer* renderer_;
  render::ResourceManager* resources_;
  std::vector<std::optional<std::uint64_t>> layer_serials_;  // per layer; [0] stays empty
  std::vector<RenderInstance> instances_;                    // draw()'s scratch
  std::vector<RenderInstance> sorted_;                       // by slot
  std::vector<glm::mat4> palettes_;                          // gathered when slots are not 0..n-1
  std::vector<glm::mat4> transforms_;                        // identity, one per instance
  std::vector<std::uint32_t> layers_;
  // LodJob over sorted_ (their spheres from their root palettes): visible_ and levels_.
  Status choose_levels(std::span<const glm::mat4> palettes, const render::Camera& camera, int target_height);

  std::optional<LevelOfDetail> detail_;
  std::vector<std::uint8_t> slot_levels_;    // per slot: last frame's level, or no_previous_level
  std::vector<std::uint64_t> slot_serials_;  // per slot: the horse that level belongs to
  std::vector<BoundingSphere> spheres_;      // per instance, slot order
  std::vector<float> scales_;
  std::vector<std::uint8_t> previous_, levels_, visible_;
  std::vector<std::uint8_t> drawn_levels_;  // per drawn instance
  std::vector<std::uint32_t> drawn_layers_;
  RenderStats stats_;
};

}  // namespace herd::systems
