#include "herd/systems/render_system.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>

namespace herd::systems {
namespace {

// What the jobs need of a frame's camera: its view-projection, eye, height in pixels and field of view.
LodCamera lod_camera(const render::Camera& camera, int target_height) {
  return {camera.projection * camera.view, camera.position, static_cast<float>(target_height),
          2.0f * std::atan(1.0f / camera.projection[1][1])};
}

}  // namespace

RenderSystem::RenderSystem(render::CrowdRenderer& renderer, render::ResourceManager& resources)
    : renderer_(&renderer), resources_(&resources) {
  const auto arrays = static_cast<std::size_t>(renderer.array_count());
  free_layers_.resize(arrays);
  for (std::size_t a = 0; a < arrays; ++a) {
    const auto layers = static_cast<std::uint32_t>(renderer.layer_count(static_cast<int>(a)));
    // Highest first: the lowest free layer is the one taken next.
    for (std::uint32_t layer = layers; layer-- > 1;) free_layers_[a].push_back(layer);
  }
}

CoatPlace RenderSystem::place_of_slot(std::uint32_t slot) const {
  if (slot >= shown_.size()) return {};
  return {shown_[slot].array, shown_[slot].layer};
}

Status RenderSystem::set_coat_classes(CoatClassSettings settings) {
  if (!(settings.texels_per_pixel > 0.0f) || !std::isfinite(settings.texels_per_pixel))
    return Error{"RenderSystem: coat classes: texels_per_pixel must be positive"};
  if (!(settings.coarsen_band > 0.0f && settings.coarsen_band <= 1.0f))
    return Error{"RenderSystem: coat classes: coarsen_band must be in (0, 1]"};
  if (!renderer_->array_of_size(settings.default_size))
    return Error{"RenderSystem: coat classes: default_size " + std::to_string(settings.default_size) +
                 " is the size of none of the renderer's coat arrays"};
  // A class a size: its arrays' layers together, largest size first.
  std::vector<int> sizes;
  for (int a = 0; a < renderer_->array_count(); ++a) sizes.push_back(renderer_->texture_size(a));
  std::sort(sizes.begin(), sizes.end(), std::greater<>());
  sizes.erase(std::unique(sizes.begin(), sizes.end()), sizes.end());
  if (sizes.size() > static_cast<std::size_t>(max_coat_classes))
    return Error{"RenderSystem: coat classes: the renderer's arrays have more sizes than " +
                 std::to_string(max_coat_classes)};
  class_sizes_ = sizes;
  class_capacities_.assign(sizes.size(), 0);
  class_of_array_.clear();
  for (int a = 0; a < renderer_->array_count(); ++a) {
    const auto k = static_cast<std::size_t>(
        std::find(sizes.begin(), sizes.end(), renderer_->texture_size(a)) - sizes.begin());
    class_of_array_.push_back(static_cast<std::uint8_t>(k));
    class_capacities_[k] += renderer_->layer_count(a) - 1;
  }
  coat_classes_ = settings;
  return Ok{};
}

CoatPlace RenderSystem::take_layer(int size) {
  for (int a = 0; a < renderer_->array_count(); ++a) {
    std::vector<std::uint32_t>& free = free_layers_[static_cast<std::size_t>(a)];
    if (renderer_->texture_size(a) != size || free.empty()) continue;
    const std::uint32_t layer = free.back();
    free.pop_back();
    return {a, layer};
  }
  return {};
}

void RenderSystem::give_back(ShownCoat& shown) {
  if (shown.layer == render::CrowdRenderer::base_layer) return;
  std::vector<std::uint32_t>& free = free_layers_[static_cast<std::size_t>(shown.array)];
  // Kept highest first, so that layers are taken lowest first whatever order they came back in.
  free.insert(std::lower_bound(free.begin(), free.end(), shown.layer, std::greater<>()), shown.layer);
  shown = {};
}

Status RenderSystem::adopt(VariationComponent& v, ShownCoat& shown) {
  const render::TargetHandle handle{v.texture.id};
  const render::RenderTarget* texture = resources_->get(handle);
  Status status = Ok{};
  if (texture != nullptr) {
    const int size = texture->key.width;
    // Its slot's layer when that is of the coat's size (the coat before it goes, as the horse was
    // recycled or its coat remade at that size); else a free one, and the old one is given back.
    const bool in_place =
        shown.layer != render::CrowdRenderer::base_layer && renderer_->texture_size(shown.array) == size;
    const CoatPlace place = in_place ? CoatPlace{shown.array, shown.layer} : take_layer(size);
    if (!renderer_->array_of_size(size)) {
      ++stats_.copy_failures;
      status = Error{"RenderSystem: horse " + std::to_string(v.serial) + ": a " + std::to_string(size) +
                     "px coat fits none of the renderer's coat arrays"};
    } else if (place.layer == render::CrowdRenderer::base_layer) {
      ++stats_.coats_without_layer;  // every array of its size is full: asked again
      shown.homeless = v.serial;
    } else if (const Status copied = renderer_->set_layer(place.array, place.layer, texture->texture);
               copied) {
      if (!in_place) give_back(shown);
      shown = {v.serial, place.array, place.layer, std::nullopt};
      ++stats_.copies;
    } else {
      ShownCoat taken{0, place.array, place.layer, std::nullopt};
      give_back(in_place ? shown : taken);
      ++stats_.copy_failures;
      status = Error{"RenderSystem: horse " + std::to_string(v.serial) + ": " + copied.error().message};
    }
    // Adopted: the layer holds the coat now (or nothing can), so the target goes back to the pool.
    resources_->release(handle);
  }
  v.texture = {};
  return status;
}

Status RenderSystem::set_level_of_detail(LevelOfDetail settings) {
  if (settings.level_errors.size() != static_cast<std::size_t>(renderer_->level_count())) {
    return Error{"RenderSystem: level of detail: " + std::to_string(settings.level_errors.size()) +
                 " level errors for a renderer of " + std::to_string(renderer_->level_count()) + " levels"};
  }
  if (!(settings.bound_radius > 0.0f) || !std::isfinite(settings.bound_radius))
    return Error{"RenderSystem: level of detail: the bound's radius must be positive"};
  if (!(settings.error_px > 0.0f) || !std::isfinite(settings.error_px))
    return Error{"RenderSystem: level of detail: error_px must be positive"};
  detail_ = std::move(settings);
  return Ok{};
}

std::optional<std::uint64_t> RenderSystem::layer_serial(std::uint32_t layer, int array) const {
  if (layer == render::CrowdRenderer::base_layer) return std::nullopt;
  for (const ShownCoat& shown : shown_) {
    if (shown.array == array && shown.layer == layer) return shown.serial;
  }
  return std::nullopt;
}

void RenderSystem::choose_coat_classes(const render::Camera& camera, int target_height) {
  const std::size_t count = sorted_.size();
  screen_px_.assign(count, 0.0f);
  held_classes_.resize(count);
  wanted_classes_.resize(count);
  class_order_.resize(count);
  const LodCamera lens = lod_camera(camera, target_height);
  for (std::size_t i = 0; i < count; ++i) {
    const VariationComponent& v = *sorted_[i].variation;
    if (visible_[i] != 0) {
      const BoundingSphere& sphere = spheres_[i];
      const float distance = std::max(glm::length(sphere.centre - camera.position), sphere.radius);
      screen_px_[i] = projected_pixels(2.0f * sphere.radius, distance, lens);
    }
    // The class of the coat it has, or of the one being made for it.
    const ShownCoat& shown = shown_[sorted_[i].slot];
    std::uint8_t held = no_coat_class;
    if (v.state == ComponentState::pending) {
      const int size = v.coat_size > 0 ? v.coat_size : coat_classes_->default_size;
      const auto k = std::find(class_sizes_.begin(), class_sizes_.end(), size);
      if (k != class_sizes_.end()) held = static_cast<std::uint8_t>(k - class_sizes_.begin());
    } else if (shown.serial == v.serial && shown.layer != render::CrowdRenderer::base_layer) {
      held = class_of_array_[static_cast<std::size_t>(shown.array)];
    }
    held_classes_[i] = held;
  }
  CoatClassJob job;
  job.sizes = class_sizes_;
  job.capacities = class_capacities_;
  job.texels_per_pixel = coat_classes_->texels_per_pixel;
  job.coarsen_band = coat_classes_->coarsen_band;
  job.screen_px = screen_px_;
  job.visible = visible_;
  job.previous = held_classes_;
  job.order = class_order_;
  job.classes = wanted_classes_;
  job.run();  // the spans and settings were checked when they were set
  // A pending horse's coat is made at its class's size (where it is not begun yet); a ready horse
  // whose coat belongs in another class has the same coat made at that size, and shows the coat
  // it has until the new one is adopted. A coat is made only for a class with a layer free for
  // it (free layers less the coats on their way there), or for a smaller class than the horse's
  // (its layer then goes back): no coat is made that could not be shown. Two horses that would
  // swap full classes keep their coats (both valid, one of them larger than it needs).
  free_for_class_.assign(class_sizes_.size(), 0);
  for (std::size_t a = 0; a < free_layers_.size(); ++a)
    free_for_class_[class_of_array_[a]] += static_cast<int>(free_layers_[a].size());
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint8_t wanted = wanted_classes_[i];
    if (sorted_[i].variation->state == ComponentState::pending && wanted != no_coat_class)
      --free_for_class_[wanted];
  }
  for (std::size_t i = 0; i < count; ++i) {
    VariationComponent& v = *sorted_[i].variation;
    const ShownCoat& shown = shown_[sorted_[i].slot];
    const std::uint8_t wanted = wanted_classes_[i];
    if (wanted == no_coat_class) continue;
    if (v.state == ComponentState::pending) {
      v.coat_size = class_sizes_[wanted];
      continue;
    }
    const std::uint8_t held = held_classes_[i];  // a ready horse's: the class of the coat it shows
    const bool moves = held != no_coat_class && held != wanted;
    if (!moves && shown.homeless != v.serial) continue;
    const bool smaller = moves && wanted > held;
    if (!smaller && free_for_class_[wanted] <= 0) continue;
    --free_for_class_[wanted];
    v.coat_size = class_sizes_[wanted];
    v.state = ComponentState::pending;
    ++stats_.coat_class_changes;
  }
}

Status RenderSystem::choose_levels(std::span<const glm::mat4> palettes, const render::Camera& camera,
                                   int target_height) {
  const std::size_t count = sorted_.size();
  const auto joints = static_cast<std::size_t>(renderer_->joint_count());
  spheres_.resize(count);
  scales_.resize(count);
  previous_.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t slot = sorted_[i].slot;
    // The root palette places the bound: its translation where the horse stands, its scale the
    // horse's (palettes are world space: the instance transforms are identity).
    const glm::mat4& root = palettes[std::size_t{slot} * joints];
    spheres_[i] = root_sphere(root, detail_->bound_centre, detail_->bound_radius);
    scales_[i] = palette_scale(root);
    if (slot >= slot_levels_.size()) {
      slot_levels_.resize(std::size_t{slot} + 1, no_previous_level);
      slot_serials_.resize(std::size_t{slot} + 1, 0);
    }
    // A recycled horse is a new horse: no hysteresis from the one before it.
    if (slot_serials_[slot] != sorted_[i].variation->serial) slot_levels_[slot] = no_previous_level;
    slot_serials_[slot] = sorted_[i].variation->serial;
    previous_[i] = slot_levels_[slot];
  }
  LodJob job;
  job.camera = lod_camera(camera, target_height);
  job.level_errors = detail_->level_errors;
  job.error_px = detail_->error_px;
  job.cull = detail_->cull;
  job.select = detail_->select;
  job.spheres = spheres_;
  job.scales = scales_;
  job.previous = previous_;
  job.levels = levels_;
  job.visible = visible_;
  if (!job.run()) return Error{"RenderSystem: the level-of-detail job refused the frame (camera or bounds)"};
  for (std::size_t i = 0; i < count; ++i) {
    if (visible_[i] != 0) slot_levels_[sorted_[i].slot] = levels_[i];
  }
  return Ok{};
}

Result<bool> RenderSystem::sort_instances(std::span<const RenderInstance> instances,
                                          std::span<const glm::mat4> palettes) {
  sorted_.assign(instances.begin(), instances.end());
  std::sort(sorted_.begin(), sorted_.end(),
            [](const RenderInstance& a, const RenderInstance& b) { return a.slot < b.slot; });
  const auto joints = static_cast<std::size_t>(renderer_->joint_count());
  bool dense = true;
  for (std::size_t i = 0; i < sorted_.size(); ++i) {
    const RenderInstance& instance = sorted_[i];
    if (instance.variation == nullptr) return Error{"RenderSystem: an instance without a VariationComponent"};
    if ((std::size_t{instance.slot} + 1) * joints > palettes.size()) {
      return Error{"RenderSystem: slot " + std::to_string(instance.slot) +
                   " lies beyond the palette buffer (" +
                   std::to_string(palettes.size() / (joints == 0 ? 1 : joints)) + " slots)"};
    }
    if (i > 0 && sorted_[i - 1].slot == instance.slot) {
      return Error{"RenderSystem: two horses in slot " + std::to_string(instance.slot)};
    }
    dense = dense && instance.slot == i;
  }
  if (!sorted_.empty() && sorted_.back().slot >= shown_.size())
    shown_.resize(std::size_t{sorted_.back().slot} + 1);
  return dense;
}

Status RenderSystem::select(std::span<const glm::mat4> palettes, const render::Camera& camera,
                            int target_height, std::span<const std::uint8_t> unposed) {
  // Which horses are drawn, at which level: all at level 0 without level-of-detail settings.
  const std::size_t count = sorted_.size();
  visible_.assign(count, 1);
  levels_.assign(count, 0);
  if (detail_) {
    if (Status chosen = choose_levels(palettes, camera, target_height); !chosen) return chosen;
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (sorted_[i].slot < unposed.size() && unposed[sorted_[i].slot] != 0) visible_[i] = 0;
  }
  if (detail_ && coat_classes_) choose_coat_classes(camera, target_height);
  return Ok{};
}

Status RenderSystem::choose_coat_sizes(std::span<const RenderInstance> instances,
                                       std::span<const glm::mat4> palettes, const render::Camera& camera,
                                       int target_height) {
  Result<bool> sorted = sort_instances(instances, palettes);
  if (!sorted) return sorted.error();
  return select(palettes, camera, target_height, {});
}

Status RenderSystem::draw_instances(std::span<const RenderInstance> instances,
                                    std::span<const glm::mat4> palettes, const render::FrameTarget& target,
                                    const render::Camera& camera, const render::Light& light,
                                    std::span<const std::uint8_t> unposed) {
  // Bad input draws nothing and touches no texture.
  Result<bool> sorted = sort_instances(instances, palettes);
  if (!sorted) return sorted.error();
  const bool dense = *sorted;  // slots 0..n-1: the palette buffer is passed as it is
  const auto joints = static_cast<std::size_t>(renderer_->joint_count());

  const auto selecting = std::chrono::steady_clock::now();
  Status status = Ok{};
  layers_.clear();
  arrays_.clear();
  std::size_t in_use = 0;
  for (const RenderInstance& instance : sorted_) {
    VariationComponent& v = *instance.variation;
    ShownCoat& shown = shown_[instance.slot];
    if (v.state == ComponentState::ready && v.texture) {
      if (Status adopted = adopt(v, shown); !adopted && status) status = adopted;
    }
    // A ready horse whose layer holds another horse's coat (its own failed, or had none) lets
    // the layer go: it shows the base coat.
    if (v.state == ComponentState::ready && shown.serial != v.serial) give_back(shown);
    const bool shows = shown.layer != render::CrowdRenderer::base_layer;
    if (shows) ++in_use;
    layers_.push_back(shows ? shown.layer : render::CrowdRenderer::base_layer);
    arrays_.push_back(static_cast<std::uint8_t>(shows ? shown.array : 0));
  }

  const std::size_t count = sorted_.size();
  if (Status selected = select(palettes, camera, target.height, unposed); !selected) return selected;

  // The drawn horses' palettes, layers and levels, in slot order: the palette buffer as it is when
  // every slot 0..n-1 is drawn, gathered otherwise.
  const bool all_visible = std::find(visible_.begin(), visible_.end(), 0) == visible_.end();
  std::span<const glm::mat4> instance_palettes = palettes.first(count * joints);
  std::span<const std::uint32_t> instance_layers = layers_;
  std::span<const std::uint8_t> instance_levels = levels_;
  std::span<const std::uint8_t> instance_arrays = arrays_;
  if (!dense || !all_visible) {
    palettes_.clear();
    drawn_layers_.clear();
    drawn_levels_.clear();
    drawn_arrays_.clear();
    for (std::size_t i = 0; i < count; ++i) {
      if (visible_[i] == 0) continue;
      const auto first =
          palettes.begin() + static_cast<std::ptrdiff_t>(std::size_t{sorted_[i].slot} * joints);
      palettes_.insert(palettes_.end(), first, first + static_cast<std::ptrdiff_t>(joints));
      drawn_layers_.push_back(layers_[i]);
      drawn_levels_.push_back(levels_[i]);
      drawn_arrays_.push_back(arrays_[i]);
    }
    instance_palettes = palettes_;
    instance_layers = drawn_layers_;
    instance_levels = drawn_levels_;
    instance_arrays = drawn_arrays_;
  }
  transforms_.assign(instance_layers.size(), glm::mat4(1.0f));

  const auto submitting = std::chrono::steady_clock::now();
  const Status drawn = renderer_->draw(target, camera, light,
                                       render::CrowdInstances{instance_palettes, transforms_, instance_layers,
                                                              instance_levels, instance_arrays});
  const auto submitted = std::chrono::steady_clock::now();
  stats_.select_ms = std::chrono::duration<double, std::milli>(submitting - selecting).count();
  stats_.submit_ms = std::chrono::duration<double, std::milli>(submitted - submitting).count();
  ++stats_.frames;
  stats_.instances = count;
  stats_.layers_in_use = in_use;
  stats_.coats_per_array.assign(static_cast<std::size_t>(renderer_->array_count()), 0);
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    if (layers_[i] != render::CrowdRenderer::base_layer) ++stats_.coats_per_array[arrays_[i]];
  }
  stats_.culled = count - instance_layers.size();
  stats_.drawn_per_level.assign(static_cast<std::size_t>(renderer_->level_count()), 0);
  for (std::uint8_t level : instance_levels) ++stats_.drawn_per_level[level];
  if (!drawn) return drawn;
  return status;
}

}  // namespace herd::systems
