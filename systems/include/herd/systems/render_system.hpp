#pragma once
// Drawing the herd (issue 5 §4): a thin system over render::CrowdRenderer. Every horse is one
// instance of one instanced draw (CrowdRenderer::draw, called once a frame), its palette taken
// from the simulation's palette buffer at its AnimationComponent::slot (already world space, so
// the instance transforms are identity) and its coat from its layer of the renderer's texture
// array.
//
// Layers: a ready horse with a texture has it copied (CrowdRenderer::set_layer) into a layer of
// the coat array of its size: its slot's layer when that is in the same array (the slot's coat
// before it, as after a recycle), else the lowest free one. The coat is then ADOPTED: the handle
// goes back to the ResourceManager at once and VariationComponent::texture becomes {} (the state
// stays ready), so a live horse costs one layer and the released target is the pool hit of the
// next generation. The system remembers per slot which serial's coat it shows where. Per frame,
// a horse shows:
//   ready, its slot's layer shows its serial → that layer
//   ready, otherwise (no coat: enabled == false, a failed generation, its array full) → the base
//                                              layer 0 (and the slot's layer is given back)
//   pending (its new coat is not made yet)   → what its slot's layer holds (off screen anyway:
//                                              recycled horses restart behind the scene edge;
//                                              a coat being remade at another size: the old
//                                              one), 0 if nothing
// Horses beyond the capacity have their ready textures released too (they show layer 0).
//
// Coat size classes (issue 18 §2), once set_coat_classes() is called on a renderer with a coat
// array per class (CrowdRendererConfig::smaller_array_slots) and with levels of detail set: each
// frame a CoatClassJob chooses every horse's class from how large its bound is drawn, and a ready
// horse whose coat is in another class gets VariationComponent::coat_size set to that class's edge
// and its state to pending, so the VariationSystem makes the same coat (same roll) at that size,
// within its budget, while the horse shows its old one.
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
#include "herd/systems/coat_classes.hpp"
#include "herd/systems/components.hpp"
#include "herd/systems/lod_job.hpp"

namespace herd::systems {

/// Where a horse's coat is on show: a layer of a coat array (layer 0: the base coat).
struct CoatPlace {
  int array = 0;
  std::uint32_t layer = 0;
  friend bool operator==(const CoatPlace&, const CoatPlace&) = default;
};

/// What RenderSystem needs to choose coat classes (set_coat_classes()).
struct CoatClassSettings {
  int default_size = 0;           ///< the edge coats are made at when coat_size is 0 (VariationSystem's)
  float texels_per_pixel = 4.0f;  ///< CoatClassJob::texels_per_pixel
  float coarsen_band = 0.8f;      ///< CoatClassJob::coarsen_band
};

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
  std::vector<std::size_t> coats_per_array;  ///< of those, per coat array
  std::uint64_t coat_class_changes = 0;      ///< coats asked to be made again at another class's size
  std::uint64_t coats_without_layer = 0;     ///< coats that found their array full (released, asked again)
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

  /// With coat classes: the classes draw() would choose (levels, culling, the class job), drawing
  /// nothing and adopting no texture; pending horses get their class's coat size. For the coats
  /// of a first frame, made before it is drawn (the parade's warm start).
  template <class R>
  requires ecs::RegistryFor<R, VariationComponent, AnimationComponent> Status choose_coat_sizes(
      R& registry, std::span<const glm::mat4> palettes, const render::Camera& camera, int target_height) {
    instances_.clear();
    registry.template view<VariationComponent, AnimationComponent>().each(
        [this](auto, VariationComponent& v, AnimationComponent& a) {
          instances_.push_back({a.slot, &v});
        });
    return choose_coat_sizes(instances_, palettes, camera, target_height);
  }
  /// The same on `instances`.
  Status choose_coat_sizes(std::span<const RenderInstance> instances, std::span<const glm::mat4> palettes,
                           const render::Camera& camera, int target_height);

  /// draw()'s work on `instances` (any order, distinct slots), for callers that keep their
  /// components elsewhere.
  Status draw_instances(std::span<const RenderInstance> instances, std::span<const glm::mat4> palettes,
                        const render::FrameTarget& target, const render::Camera& camera,
                        const render::Light& light, std::span<const std::uint8_t> unposed = {});

  /// Chooses levels and culls from now on (see above). An Error, and nothing changed, for
  /// errors that do not match the renderer's level_count(), a bound radius that is not positive,
  /// or an error_px that is not.
  Status set_level_of_detail(LevelOfDetail settings);

  /// Chooses coat classes from now on (see above). An Error, and nothing changed, for settings
  /// out of range, a default_size that is no array's, or more arrays than max_coat_classes.
  Status set_coat_classes(CoatClassSettings settings);

  /// Where slot `slot`'s coat is kept (layer 0: none).
  [[nodiscard]] CoatPlace place_of_slot(std::uint32_t slot) const;
  /// The serial whose coat `layer` of coat array `array` shows (none for the base layer, an
  /// unused or failed one): a scan of the slots, for inspection.
  [[nodiscard]] std::optional<std::uint64_t> layer_serial(std::uint32_t layer, int array = 0) const;
  /// The layers, and their coat arrays, each instance of the last frame used, in slot order.
  [[nodiscard]] std::span<const std::uint32_t> last_layers() const { return layers_; }
  [[nodiscard]] std::span<const std::uint8_t> last_arrays() const { return arrays_; }
  /// The classes the last frame chose (with coat classes), and the diameters on screen (pixels;
  /// 0 out of view) they were chosen from, in slot order.
  [[nodiscard]] std::span<const std::uint8_t> last_coat_classes() const { return wanted_classes_; }
  [[nodiscard]] std::span<const float> last_screen_px() const { return screen_px_; }
  /// Counters.
  [[nodiscard]] const RenderStats& stats() const { return stats_; }

 private:
  // A slot's coat on show: whose, where (layer 0: none), and the serial whose coat found its
  // array full (asked again).
  struct ShownCoat {
    std::uint64_t serial = 0;
    int array = 0;
    std::uint32_t layer = 0;
    std::optional<std::uint64_t> homeless;
  };
  // sorted_ from `instances`, checked against `palettes`; whether the slots are 0..n-1.
  Result<bool> sort_instances(std::span<const RenderInstance> instances, std::span<const glm::mat4> palettes);
  // visible_, levels_ and (with coat classes) the classes over sorted_.
  Status select(std::span<const glm::mat4> palettes, const render::Camera& camera, int target_height,
                std::span<const std::uint8_t> unposed);
  // A free layer of an array of `size`², the lowest of the first with room (layer 0: none).
  CoatPlace take_layer(int size);
  // Gives the layer of `shown` back (none: nothing) and empties it.
  void give_back(ShownCoat& shown);
  // Copies v's ready texture into a layer (see above) and releases it.
  Status adopt(VariationComponent& v, ShownCoat& shown);
  // CoatClassJob over sorted_ (after the levels: spheres_, visible_), and the requests it makes.
  void choose_coat_classes(const render::Camera& camera, int target_height);

  render::CrowdRenderer* renderer_;
  render::ResourceManager* resources_;
  std::vector<std::vector<std::uint32_t>> free_layers_;  // per array, highest first
  std::vector<ShownCoat> shown_;                         // per slot
  std::vector<RenderInstance> instances_;                // draw()'s scratch
  std::vector<RenderInstance> sorted_;                   // by slot
  std::vector<glm::mat4> palettes_;                      // gathered when slots are not 0..n-1
  std::vector<glm::mat4> transforms_;                    // identity, one per instance
  std::vector<std::uint32_t> layers_;
  std::vector<std::uint8_t> arrays_;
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
  std::vector<std::uint8_t> drawn_arrays_;

  std::optional<CoatClassSettings> coat_classes_;
  std::vector<int> class_sizes_, class_capacities_;  // per class (a size, largest first)
  std::vector<std::uint8_t> class_of_array_;         // per coat array
  std::vector<float> screen_px_;                     // per instance, slot order
  std::vector<std::uint8_t> held_classes_, wanted_classes_;
  std::vector<std::uint32_t> class_order_;
  std::vector<int> free_for_class_;  // per class: free layers less the coats on their way
  RenderStats stats_;
};

}  // namespace herd::systems
