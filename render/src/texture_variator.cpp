#include "herd/render/texture_variator.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>

#include <epoxy/gl.h>

#include "herd/render/image_io.hpp"
#include "pass_gl.hpp"

namespace herd::render {
namespace {

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

Status check_procedural(const ProceduralTexture& t, const std::string& where) {
  if (!finite(t.frequency)) return Error{where + ": frequency: not finite"};
  if (!finite(t.displacement)) return Error{where + ": displacement: not finite"};
  if (!std::isfinite(t.threshold)) return Error{where + ": threshold: not finite"};
  if (!std::isfinite(t.sharpness)) return Error{where + ": sharpness: not finite"};
  if (!std::isfinite(t.distortion)) return Error{where + ": distortion: not finite"};
  if (!std::isfinite(t.bounds_falloff) || t.bounds_falloff < 0.0f) {
    return Error{where + ": bounds_falloff: must be finite and not negative"};
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (std::isnan(t.bounds_min[axis]) || std::isnan(t.bounds_max[axis]) || t.bounds_min[axis] > t.bounds_max[axis]) {
      return Error{where + ": bounds: min " + "xyz"[axis] + " is above max " + "xyz"[axis]};
    }
  }
  return Ok{};
}

// Releases what it holds unless dismissed: nothing stays acquired when generate() fails.
class HeldTargets {
 public:
  explicit HeldTargets(ResourceManager& resources) : resources_(resources) {}
  HeldTargets(const HeldTargets&) = delete;
  HeldTargets& operator=(const HeldTargets&) = delete;
  ~HeldTargets() { release_all(); }
  void add(TargetHandle handle) { held_.push_back(handle); }
  /// Releases one held target now (it was consumed).
  void release(TargetHandle handle) {
    const auto it = std::find(held_.begin(), held_.end(), handle);
    if (it == held_.end()) return;
    resources_.release(handle);
    held_.erase(it);
  }
  /// Stops holding everything: the caller keeps the targets.
  void dismiss() { held_.clear(); }
  void release_all() {
    for (TargetHandle handle : held_) resources_.release(handle);
    held_.clear();
  }

 private:
  ResourceManager& resources_;
  std::vector<TargetHandle> held_;
};

// Accumulates per-pass wall time, waiting for the GPU at each mark when timing.
class PassClock {
 public:
  PassClock(VariationStats* stats, bool timed) : stats_(stats), timed_(timed && stats != nullptr) {
    if (timed_) {
      glFinish();
      last_ = std::chrono::steady_clock::now();
    }
  }
  void mark(VariationPass pass, int draws = 1) {
    if (stats_ == nullptr) return;
    stats_->draws[static_cast<int>(pass)] += draws;
    if (!timed_) return;
    glFinish();
    const auto now = std::chrono::steady_clock::now();
    stats_->milliseconds[static_cast<int>(pass)] += std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
  }

 private:
  VariationStats* stats_;
  bool timed_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace

std::string_view to_string(VariationPass pass) {
  switch (pass) {
    case VariationPass::procedural: return "procedural";
    case VariationPass::blend: return "blend";
    case VariationPass::filter: return "filter";
    case VariationPass::dilation: return "dilation";
    case VariationPass::mipmaps: return "mipmaps";
  }
  return "?";
}

std::uint32_t PreparedModel::mask_texture(std::string_view name) const {
  for (const auto& [mask_name, texture] : masks_) {
    if (mask_name == name) return texture.id();
  }
  return 0;
}

std::vector<std::string> PreparedModel::mask_names() const {
  std::vector<std::string> names;
  for (const auto& mask : masks_) names.push_back(mask.first);
  return names;
}

Result<TextureVariator> TextureVariator::create(ResourceManager& resources, const ContextInfo& info,
                                                const VariatorConfig& config) {
  VariatorConfig filled = config;
  const int gl_units = info.max_texture_image_units;
  if (filled.texture_units == 0) filled.texture_units = gl_units;
  if (filled.texture_units > gl_units) {
    return Error{"texture variator: texture_units: " + std::to_string(filled.texture_units) +
                 " requested but the GPU has " + std::to_string(gl_units)};
  }
  if (filled.texture_units < 3) {
    return Error{"texture variator: texture_units: " + std::to_string(filled.texture_units) + " (needs at least 3)"};
  }
  if (filled.dilation_iterations == 0) filled.dilation_iterations = default_dilation_iterations;
  if (filled.dilation_iterations < 0) filled.dilation_iterations = 0;
  if (filled.mask_downscale == 0) filled.mask_downscale = 1;
  if (filled.mask_downscale != 1 && filled.mask_downscale != 2 && filled.mask_downscale != 4) {
    return Error{"texture variator: mask_downscale: " + std::to_string(filled.mask_downscale) + " (must be 1, 2 or 4)"};
  }
  auto procedural = ProceduralPass::create();
  if (!procedural) return procedural.error();
  auto positions = PositionMapPass::create();
  if (!positions) return positions.error();
  auto blender = TextureBlender::create(gl_units, filled.texture_units);
  if (!blender) return blender.error();
  auto filter = ColourFilterPass::create(filled.texture_units);
  if (!filter) return filter.error();
  auto dilation = DilationPass::create();
  if (!dilation) return dilation.error();
  return TextureVariator(resources, std::move(procedural).value(), std::move(positions).value(),
                         std::move(blender).value(),
                         std::move(filter).value(), std::move(dilation).value(), filled, info.max_texture_size);
}

Result<PreparedModel> TextureVariator::prepare(const anim::Model& model) const {
  auto data = collect_uv_mesh(model);
  if (!data) return data.error();

  int base_index = -1;
  for (const anim::Mesh& mesh : model.meshes) {
    for (const anim::Primitive& primitive : mesh.primitives) {
      if (base_index >= 0) break;
      if (primitive.material < 0 || primitive.material >= static_cast<int>(model.materials.size())) continue;
      const int texture = model.materials[static_cast<std::size_t>(primitive.material)].base_color_texture;
      if (texture >= 0 && texture < static_cast<int>(model.images.size())) base_index = texture;
    }
  }
  if (base_index < 0) return Error{"model: materials: no base-colour texture to vary"};
  const anim::Image& base_image = model.images[static_cast<std::size_t>(base_index)];

  PreparedModel prepared;
  prepared.cache_ = std::make_unique<PreparedModel::Cache>();
  prepared.cache_->resources = resources_;
  auto mesh = UvMesh::create(std::move(data).value());
  if (!mesh) return mesh.error();
  prepared.mesh_ = std::make_unique<UvMesh>(std::move(mesh).value());

  auto base = upload_texture(base_image, true);
  if (!base) return Error{"model: base texture '" + base_image.name + "': " + base.error().message};
  prepared.base_ = std::move(base).value();
  prepared.base_width_ = base_image.width;
  prepared.base_height_ = base_image.height;
  glTextureParameteri(prepared.base_.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTextureParameteri(prepared.base_.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(prepared.base_.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(prepared.base_.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);

  for (const anim::Image& mask : model.masks) {
    if (mask.name.empty()) return Error{"model: masks: a mask has no name"};
    if (mask.channels != 1) {
      return Error{"model: mask '" + mask.name + "': channels: " + std::to_string(mask.channels) +
                   " (masks have one channel)"};
    }
    auto texture = upload_texture(mask, false);
    if (!texture) return Error{"model: mask '" + mask.name + "': " + texture.error().message};
    glTextureParameteri(texture->id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(texture->id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(texture->id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(texture->id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    prepared.masks_.emplace_back(mask.name, std::move(texture).value());
  }
  return prepared;
}

Result<const PreparedModel::SizeCache*> TextureVariator::size_cache(const PreparedModel& model, int size,
                                                                    bool dilation_map, bool mask_tiles,
                                                                    bool dilated) const {
  auto& sizes = model.cache_->sizes;
  const int key = 2 * size + (dilated ? 1 : 0);
  auto it = sizes.find(key);
  if (it == sizes.end()) {
    const TargetKey target_key{size, size, TextureFormat::rgba32f, false};
    auto target = resources_->acquire(target_key, PreparedModel::cache_owner);
    if (!target) return target.error();
    positions_.render(model.mesh(), *resources_->get(*target));
    if (dilated) {
      // Masks rendered smaller than the output are sampled bilinearly: positions extrapolated a
      // few texels past the charts keep the texels at a chart's edge from averaging in zeros.
      auto spare = resources_->acquire(target_key);
      if (!spare) {
        resources_->release(*target);
        return spare.error();
      }
      dilation_.run(*resources_->get(*target), *resources_->get(*spare), 2);
      resources_->release(*spare);
    }
    it = sizes.emplace(key, PreparedModel::SizeCache{*target, nullptr, nullptr, nullptr}).first;
  }
  PreparedModel::SizeCache& cache = it->second;
  const bool need_map = dilation_map && (!cache.dilation || cache.dilation->margin() != config_.dilation_iterations);
  const bool need_tiles = mask_tiles && !cache.mask_tiles;
  if (need_map || need_tiles) {
    // Once per size: the chart layout is fixed, so these are computed on the CPU and kept.
    auto positions = read_texture_float(resources_->get(cache.positions)->texture, 4);
    if (!positions) return positions.error();
    if (need_map) {
      anim::Image coverage{"coverage", positions->width, positions->height, 1, {}};
      coverage.pixels.resize(static_cast<std::size_t>(positions->width) * positions->height);
      for (std::size_t i = 0; i < coverage.pixels.size(); ++i) {
        coverage.pixels[i] = positions->pixels[4 * i + 3] >= 0.5f ? 255 : 0;
      }
      auto made = DilationMap::create(coverage, config_.dilation_iterations);
      if (!made) return made.error();
      cache.dilation = std::make_unique<DilationMap>(std::move(made).value());
    }
    if (need_tiles) {
      auto made = PositionTiles::create(*positions, 8);
      if (!made) return made.error();
      cache.mask_tiles = std::make_unique<PositionTiles>(std::move(made).value());
    }
  }
  return &cache;
}

Status TextureVariator::validate(const PreparedModel& model, const TextureVariation& variation) const {
  for (std::size_t m = 0; m < variation.modifiers.size(); ++m) {
    const TextureModifier& modifier = variation.modifiers[m];
    const std::string where = "texture variation: modifier " + std::to_string(m);
    if (!std::isfinite(modifier.lightness)) return Error{where + ": lightness: not finite"};
    if (!std::isfinite(modifier.saturation)) return Error{where + ": saturation: not finite"};
    for (const std::string& name : modifier.image_masks) {
      if (model.mask_texture(name) != 0) continue;
      std::string known;
      for (const std::string& have : model.mask_names()) known += (known.empty() ? "" : ", ") + have;
      return Error{where + ": image mask '" + name + "': the model has no such mask (it has: " +
                   (known.empty() ? std::string("none") : known) + ")"};
    }
    for (std::size_t p = 0; p < modifier.procedural.size(); ++p) {
      Status status = check_procedural(modifier.procedural[p], where + ": procedural " + std::to_string(p));
      if (!status) return status;
    }
  }
  return Ok{};
}

Result<TargetHandle> TextureVariator::generate(const PreparedModel& model, const TextureVariation& variation,
                                               int size, OwnerId owner, VariationStats* stats, bool timed) const {
  if (size <= 0) return Error{"texture variation: size: " + std::to_string(size) + " (must be positive)"};
  if (max_texture_size_ > 0 && size > max_texture_size_) {
    return Error{"texture variation: size: " + std::to_string(size) + " exceeds the GPU's maximum of " +
                 std::to_string(max_texture_size_)};
  }
  if (owner == 0) return Error{"texture variation: owner: 0 (the output texture needs an owner)"};
  if (Status status = validate(model, variation); !status) return status.error();
  if (stats != nullptr) *stats = VariationStats{};

  ResourceManager& resources = *resources_;
  std::vector<const TextureModifier*> modifiers;
  for (const TextureModifier& modifier : variation.modifiers) {
    if (modifier.enabled) modifiers.push_back(&modifier);
  }
  const int per_pass = config_.fuse_filters ? filter_.layers_per_pass() : 1;
  const int chunks = std::max(1, (static_cast<int>(modifiers.size()) + per_pass - 1) / per_pass);
  const bool dilate = config_.dilation_iterations > 0;
  const int mask_size = std::max(1, size / config_.mask_downscale);
  const bool full_screen = config_.full_screen_passes;
  const bool tiled_masks = full_screen && config_.restrict_to_bounds;
  const PreparedModel::SizeCache* cache = nullptr;
  const PreparedModel::SizeCache* mask_cache = nullptr;
  if (full_screen || dilate) {
    auto made = size_cache(model, size, dilate, false, false);
    if (!made) return made.error();
    cache = *made;
  }
  if (full_screen) {
    bool needs_masks = false;
    for (const TextureModifier* m : modifiers) needs_masks = needs_masks || !m->procedural.empty();
    if (needs_masks) {
      auto for_masks = size_cache(model, mask_size, false, tiled_masks, mask_size != size);
      if (!for_masks) return for_masks.error();
      mask_cache = *for_masks;
    }
  }

  auto output = resources.acquire(TargetKey{size, size, TextureFormat::rgba8, true}, owner);
  if (!output) return output.error();
  HeldTargets output_guard(resources);
  output_guard.add(*output);
  // Full-screen, the last filter draw dilates as it goes and lands in the output; drawn over the
  // mesh, the last draw lands in the spare and one gather dilates it into the output.
  const int after_filters = (!full_screen && dilate) ? 1 : 0;
  TargetHandle spare_handle;
  HeldTargets spare_guard(resources);
  if (after_filters > 0 || chunks > 1) {
    auto spare = resources.acquire(TargetKey{size, size, TextureFormat::rgba8, false});
    if (!spare) return spare.error();
    spare_handle = *spare;
    spare_guard.add(spare_handle);
  }
  const RenderTarget* surfaces[2] = {resources.get(*output), spare_handle ? resources.get(spare_handle) : nullptr};
  PassClock clock(stats, timed);

  std::uint32_t source = model.base_texture();
  for (int chunk = 0; chunk < chunks; ++chunk) {
    HeldTargets masks(resources);
    std::vector<std::vector<BlendInput>> inputs_of;
    std::vector<std::vector<TargetHandle>> procedural_of;
    const std::size_t begin = static_cast<std::size_t>(chunk) * static_cast<std::size_t>(per_pass);
    const std::size_t end = std::min(modifiers.size(), begin + static_cast<std::size_t>(per_pass));
    // Up to 4 modifiers' unions share one RGBA target, a channel each, when the filter blends
    // every layer itself: one pass and one texture to read instead of one per modifier.
    TargetHandle shared;
    int next_channel = 0;
    if (tiled_masks && config_.fuse_procedural) {
      int with_masks = 0;
      bool fits = true;
      std::vector<std::uint32_t> images;
      for (std::size_t m = begin; m < end; ++m) {
        const TextureModifier& modifier = *modifiers[m];
        with_masks += modifier.procedural.empty() ? 0 : 1;
        const std::size_t count = (modifier.procedural.empty() ? 0 : 1) + modifier.image_masks.size();
        fits = fits && static_cast<int>(count) <= blender_.units();
        for (const std::string& name : modifier.image_masks) {
          const std::uint32_t t = model.mask_texture(name);
          if (std::find(images.begin(), images.end(), t) == images.end()) images.push_back(t);
        }
      }
      if (fits && with_masks >= 2 && with_masks <= 4 && 1 + static_cast<int>(images.size()) <= filter_.mask_units()) {
        auto target = resources.acquire(TargetKey{mask_size, mask_size, TextureFormat::rgba8, false});
        if (!target) return target.error();
        masks.add(*target);
        shared = *target;
        detail::bind_target(*resources.get(shared));
        detail::clear_bound_target();
      }
    }
    for (std::size_t m = begin; m < end; ++m) {
      const TextureModifier& modifier = *modifiers[m];
      std::vector<BlendInput> inputs;
      std::vector<TargetHandle> procedural_targets;
      if (shared && !modifier.procedural.empty()) {
        const RenderTarget& rt = *resources.get(shared);
        const std::size_t drawn = procedural_.render_tiles(resources.get(mask_cache->positions)->texture,
                                                           *mask_cache->mask_tiles, modifier.procedural, rt, next_channel);
        if (stats != nullptr) stats->procedural_triangles += drawn;
        inputs.push_back({rt.texture, MaskRole::unite, next_channel++});
        clock.mark(VariationPass::procedural);
      }
      const std::size_t targets_needed =
          (modifier.procedural.empty() || shared) ? 0 : (config_.fuse_procedural ? 1 : modifier.procedural.size());
      for (std::size_t t = 0; t < targets_needed; ++t) {
        auto target = resources.acquire(TargetKey{mask_size, mask_size, TextureFormat::r8, false});
        if (!target) return target.error();
        masks.add(*target);
        procedural_targets.push_back(*target);
        const RenderTarget& rt = *resources.get(*target);
        const std::span<const ProceduralTexture> all(modifier.procedural);
        const std::span<const ProceduralTexture> drawn_here = config_.fuse_procedural ? all : all.subspan(t, 1);
        const std::uint32_t positions = full_screen ? resources.get(mask_cache->positions)->texture : 0;
        std::size_t drawn = 0;
        if (tiled_masks) {
          drawn = procedural_.render_tiles(positions, *mask_cache->mask_tiles, drawn_here, rt);
        } else if (full_screen) {
          drawn = procedural_.render_mapped(model.mesh(), positions, drawn_here, rt, config_.restrict_to_bounds);
        } else {
          drawn = procedural_.render(model.mesh(), drawn_here, rt, config_.restrict_to_bounds);
        }
        if (stats != nullptr) stats->procedural_triangles += drawn;
        inputs.push_back({rt.texture, MaskRole::unite});
      }
      if (targets_needed > 0) clock.mark(VariationPass::procedural, static_cast<int>(targets_needed));
      for (const std::string& name : modifier.image_masks) inputs.push_back({model.mask_texture(name), MaskRole::restrict});
      inputs_of.push_back(std::move(inputs));
      procedural_of.push_back(std::move(procedural_targets));
    }

    // Which layers the filter blends itself (full-screen only): those the blender would do in one
    // pass, as long as their distinct textures fit the filter's units; the others, most inputs
    // first, go through the blender.
    std::vector<bool> fused(inputs_of.size(), false);
    if (full_screen) {
      for (std::size_t l = 0; l < inputs_of.size(); ++l) {
        fused[l] = inputs_of[l].size() <= 1 || static_cast<int>(inputs_of[l].size()) <= blender_.units();
      }
      const auto distinct = [&] {
        std::vector<std::uint32_t> seen;
        for (std::size_t l = 0; l < inputs_of.size(); ++l) {
          // A layer left to the blender reads one texture, its result (or its single input).
          const std::size_t n = fused[l] ? inputs_of[l].size() : 1;
          for (std::size_t k = 0; k < n; ++k) {
            const std::uint32_t t = fused[l] ? inputs_of[l][k].texture : 0x80000000u + static_cast<std::uint32_t>(l);
            if (std::find(seen.begin(), seen.end(), t) == seen.end()) seen.push_back(t);
          }
        }
        return static_cast<int>(seen.size());
      };
      while (distinct() > filter_.mask_units()) {
        std::size_t widest = inputs_of.size();
        for (std::size_t l = 0; l < inputs_of.size(); ++l) {
          if (fused[l] && inputs_of[l].size() > 1 &&
              (widest == inputs_of.size() || inputs_of[l].size() > inputs_of[widest].size())) {
            widest = l;
          }
        }
        if (widest == inputs_of.size()) break;  // single inputs only: they fit by layers_per_pass
        fused[widest] = false;
      }
    }
    std::vector<FusedFilterLayer> layers;
    for (std::size_t l = 0; l < inputs_of.size(); ++l) {
      const TextureModifier& modifier = *modifiers[begin + l];
      FusedFilterLayer layer{modifier.lightness, modifier.saturation, {}};
      if (fused[l] || inputs_of[l].empty()) {
        layer.masks = inputs_of[l];
      } else {
        auto blended = blender_.blend(resources, inputs_of[l], size, size);
        if (!blended) return blended.error();
        layer.masks.push_back({blended->texture, MaskRole::unite});
        if (blended->passes > 0) {
          masks.add(blended->target);
          // The procedural masks are consumed: back to the manager before the next modifier's.
          for (TargetHandle handle : procedural_of[l]) masks.release(handle);
          clock.mark(VariationPass::blend, blended->passes);
        }
      }
      layers.push_back(std::move(layer));
    }
    const int remaining = chunks - 1 - chunk;
    const RenderTarget* destination = surfaces[(after_filters + remaining) % 2];
    Status filtered = Ok{};
    if (full_screen) {
      const bool last = remaining == 0;
      filtered = filter_.apply_fused(resources.get(cache->positions)->texture,
                                     last && dilate ? cache->dilation.get() : nullptr, source, layers, *destination);
    } else {
      std::vector<FilterLayer> plain;
      for (const FusedFilterLayer& layer : layers) {
        plain.push_back({layer.lightness, layer.saturation, layer.masks.empty() ? 0u : layer.masks[0].texture});
      }
      filtered = filter_.apply(model.mesh(), source, plain, *destination);
    }
    if (!filtered) return filtered.error();
    source = destination->texture;
    clock.mark(VariationPass::filter);
    masks.release_all();
  }

  if (after_filters > 0) {
    dilation_.gather(source, *cache->dilation, *surfaces[0]);
    clock.mark(VariationPass::dilation);
  }
  glGenerateTextureMipmap(surfaces[0]->texture);
  clock.mark(VariationPass::mipmaps);
  spare_guard.release_all();
  output_guard.dismiss();
  return *output;
}

}  // namespace herd::render
