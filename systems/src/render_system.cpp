#include "herd/systems/render_system.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>

namespace herd::systems {

RenderSystem::RenderSystem(render::CrowdRenderer& renderer, render::ResourceManager& resources)
    : renderer_(&renderer), resources_(&resources) {
  layer_serials_.resize(static_cast<std::size_t>(renderer.layer_count()));
}

std::uint32_t RenderSystem::layer_of_slot(std::uint32_t slot) const {
  const std::uint64_t layer = std::uint64_t{slot} + 1;
  return layer < layer_serials_.size() ? static_cast<std::uint32_t>(layer)
                                       : render::CrowdRenderer::base_layer;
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

std::optional<std::uint64_t> RenderSystem::layer_serial(std::uint32_t layer) const {
  if (layer >= layer_serials_.size()) return std::nullopt;
  return layer_serials_[layer];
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
  job.camera = {camera.projection * camera.view, camera.position, static_cast<float>(target_height),
                2.0f * std::atan(1.0f / camera.projection[1][1])};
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

Status RenderSystem::draw_instances(std::span<const RenderInstance> instances,
                                    std::span<const glm::mat4> palettes, const render::FrameTarget& target,
                                    const render::Camera& camera, const render::Light& light,
                                    std::span<const std::uint8_t> unposed) {
  sorted_.assign(instances.begin(), instances.end());
  std::sort(sorted_.begin(), sorted_.end(),
            [](const RenderInstance& a, const RenderInstance& b) { return a.slot < b.slot; });
  const auto joints = static_cast<std::size_t>(renderer_->joint_count());

  // Bad input draws nothing and touches no texture.
  bool dense = true;  // slots 0..n-1: the palette buffer is passed as it is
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

  const auto selecting = std::chrono::steady_clock::now();
  Status status = Ok{};
  layers_.clear();
  std::size_t in_use = 0;
  for (const RenderInstance& instance : sorted_) {
    VariationComponent& v = *instance.variation;
    const std::uint32_t layer = layer_of_slot(instance.slot);
    if (v.state == ComponentState::ready && v.texture) {
      const render::TargetHandle handle{v.texture.id};
      const render::RenderTarget* texture = resources_->get(handle);
      if (texture != nullptr && layer != render::CrowdRenderer::base_layer) {
        const Status copied = renderer_->set_layer(layer, texture->texture);
        if (copied) {
          layer_serials_[layer] = v.serial;
          ++stats_.copies;
        } else {
          layer_serials_[layer].reset();
          ++stats_.copy_failures;
          if (status) {
            status = Error{"RenderSystem: horse " + std::to_string(v.serial) + ": " + copied.error().message};
          }
        }
      }
      // Adopted: the layer holds the coat now (or nothing can), so the target goes back to the pool.
      if (texture != nullptr) resources_->release(handle);
      v.texture = {};
    }
    std::uint32_t shown = render::CrowdRenderer::base_layer;
    if (layer != render::CrowdRenderer::base_layer) {
      const std::optional<std::uint64_t>& held = layer_serials_[layer];
      if (v.state == ComponentState::ready ? held == v.serial : held.has_value()) shown = layer;
    }
    if (shown != render::CrowdRenderer::base_layer) ++in_use;
    layers_.push_back(shown);
  }

  // Which horses are drawn, at which level: all at level 0 without level-of-detail settings.
  const std::size_t count = sorted_.size();
  visible_.assign(count, 1);
  levels_.assign(count, 0);
  if (detail_) {
    if (Status chosen = choose_levels(palettes, camera, target.height); !chosen) return chosen;
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (sorted_[i].slot < unposed.size() && unposed[sorted_[i].slot] != 0) visible_[i] = 0;
  }

  // The drawn horses' palettes, layers and levels, in slot order: the palette buffer as it is when
  // every slot 0..n-1 is drawn, gathered otherwise.
  const bool all_visible = std::find(visible_.begin(), visible_.end(), 0) == visible_.end();
  std::span<const glm::mat4> instance_palettes = palettes.first(count * joints);
  std::span<const std::uint32_t> instance_layers = layers_;
  std::span<const std::uint8_t> instance_levels = levels_;
  if (!dense || !all_visible) {
    palettes_.clear();
    drawn_layers_.clear();
    drawn_levels_.clear();
    for (std::size_t i = 0; i < count; ++i) {
      if (visible_[i] == 0) continue;
      const auto first =
          palettes.begin() + static_cast<std::ptrdiff_t>(std::size_t{sorted_[i].slot} * joints);
      palettes_.insert(palettes_.end(), first, first + static_cast<std::ptrdiff_t>(joints));
      drawn_layers_.push_back(layers_[i]);
      drawn_levels_.push_back(levels_[i]);
    }
    instance_palettes = palettes_;
    instance_layers = drawn_layers_;
    instance_levels = drawn_levels_;
  }
  transforms_.assign(instance_layers.size(), glm::mat4(1.0f));

  const auto submitting = std::chrono::steady_clock::now();
  const Status drawn = renderer_->draw(
      target, camera, light,
      render::CrowdInstances{instance_palettes, transforms_, instance_layers, instance_levels});
  const auto submitted = std::chrono::steady_clock::now();
  stats_.select_ms = std::chrono::duration<double, std::milli>(submitting - selecting).count();
  stats_.submit_ms = std::chrono::duration<double, std::milli>(submitted - submitting).count();
  ++stats_.frames;
  stats_.instances = count;
  stats_.layers_in_use = in_use;
  stats_.culled = count - instance_layers.size();
  stats_.drawn_per_level.assign(static_cast<std::size_t>(renderer_->level_count()), 0);
  for (std::uint8_t level : instance_levels) ++stats_.drawn_per_level[level];
  if (!drawn) return drawn;
  return status;
}

}  // namespace herd::systems
