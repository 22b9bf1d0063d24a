#include "herd/systems/render_system.hpp"

#include <algorithm>
#include <string>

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

std::optional<std::uint64_t> RenderSystem::layer_serial(std::uint32_t layer) const {
  if (layer >= layer_serials_.size()) return std::nullopt;
  return layer_serials_[layer];
}

Status RenderSystem::draw_instances(std::span<const RenderInstance> instances,
                                    std::span<const glm::mat4> palettes, const render::FrameTarget& target,
                                    const render::Camera& camera, const render::Light& light) {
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

  std::span<const glm::mat4> instance_palettes = palettes.first(sorted_.size() * joints);
  if (!dense) {
    palettes_.clear();
    for (const RenderInstance& instance : sorted_) {
      const auto first = palettes.begin() + static_cast<std::ptrdiff_t>(std::size_t{instance.slot} * joints);
      palettes_.insert(palettes_.end(), first, first + static_cast<std::ptrdiff_t>(joints));
    }
    instance_palettes = palettes_;
  }
  transforms_.assign(sorted_.size(), glm::mat4(1.0f));

  const Status drawn =
      renderer_->draw(target, camera, light, render::CrowdInstances{instance_palettes, transforms_, layers_});
  ++stats_.frames;
  stats_.instances = sorted_.size();
  stats_.layers_in_use = in_use;
  if (!drawn) return drawn;
  return status;
}

}  // namespace herd::systems
