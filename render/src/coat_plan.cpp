#include "herd/render/coat_plan.hpp"

#include <algorithm>
#include <string>
#include <utility>

#include "herd/render/colour_filter.hpp"
#include "herd/render/noise.hpp"
#include "herd/render/texture_blender.hpp"

namespace herd::render {

anim::Image coverage_of(const FloatImage& positions) {
  anim::Image coverage{"coverage", positions.width, positions.height, 1, {}};
  coverage.pixels.resize(static_cast<std::size_t>(positions.width) * positions.height);
  for (std::size_t i = 0; i < coverage.pixels.size(); ++i) {
    coverage.pixels[i] = positions.pixels[4 * i + 3] >= 0.5f ? 255 : 0;
  }
  return coverage;
}

ImageMaskTiles image_mask_tiles(const anim::Image& mask, int size) {
  ImageMaskTiles tiles{TileSet(size, size, DilationMap::tile_size),
                       TileSet(size, size, DilationMap::tile_size, true)};
  tiles.non_zero.add_non_zero(mask.pixels.data(), mask.width, mask.height);
  tiles.full.keep_full(mask.pixels.data(), mask.width, mask.height);
  return tiles;
}

namespace {

// The chunk of layers [begin, end) as one filter draw, or nothing when it does not fit the
// limits. Layer l's image masks are `masks[l]` (already folded where there were too many).
std::optional<CoatChunk> make_chunk(const CoatPlanInput& in, std::span<const std::vector<ImageMaskRef>> masks,
                                    std::size_t begin, std::size_t end, bool downscaled) {
  const std::size_t count = end - begin;
  if (count > static_cast<std::size_t>(std::min(in.limits.layers_per_draw, ColourFilterPass::max_layers))) {
    return std::nullopt;
  }
  CoatChunk chunk;
  chunk.layers.resize(count);
  // A channel for each layer whose mask is made here (a union; at the coat size also two or
  // more image masks), in order, four to a target; per target, the image masks of those with
  // image masks only, and which channels each multiplies.
  int channels = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const TextureModifier& modifier = in.layers[begin + i];
    const std::vector<ImageMaskRef>& images = masks[begin + i];
    PlannedLayer& layer = chunk.layers[i];
    layer.layer = begin + i;
    layer.lightness = modifier.lightness;
    layer.saturation = modifier.saturation;
    const bool images_only = modifier.procedural.empty();
    if (images_only && (downscaled || images.size() < 2)) {
      // Read where they lie: the first, times the others as the filter reads it.
      if (!images.empty()) {
        layer.image_mask = images[0];
        layer.restrict_by.assign(images.begin() + 1, images.end());
      }
      continue;
    }
    const int c = channels++;
    layer.channel = c;
    if (c % 4 == 0) chunk.targets.emplace_back();
    if (!images_only) {
      // A union smaller than the coat meets its image masks in the filter, at the coat's size.
      (downscaled ? layer.restrict_by : layer.draw_restrict) = images;
      continue;
    }
    PlannedTarget& target = chunk.targets.back();
    for (const ImageMaskRef image : images) {
      auto at = std::find(target.product_images.begin(), target.product_images.end(), image);
      if (at == target.product_images.end()) {
        if (target.product_images.size() >= static_cast<std::size_t>(TextureBlender::max_products)) {
          return std::nullopt;
        }
        target.product_images.push_back(image);
        target.product_uses.push_back(0);
        at = target.product_images.end() - 1;
      }
      target.product_uses[static_cast<std::size_t>(at - target.product_images.begin())] |=
          static_cast<std::uint8_t>(1u << (c % 4));
    }
  }
  // The filter binds one unit per layer's mask and one per image mask it multiplies by.
  std::size_t units = 0;
  for (const PlannedLayer& layer : chunk.layers) {
    units += (layer.channel >= 0 || layer.image_mask >= 0 ? 1 : 0) + layer.restrict_by.size();
  }
  if (units > static_cast<std::size_t>(in.limits.mask_units)) return std::nullopt;
  return chunk;
}

// The tiles a chunk's masks are drawn over and the filter shades.
void add_tiles(const CoatPlanInput& in, std::span<const std::vector<ImageMaskRef>> masks,
               std::span<const std::vector<int>> folds, CoatChunk& chunk, bool downscaled) {
  for (PlannedLayer& layer : chunk.layers) {
    const TextureModifier& modifier = in.layers[layer.layer];
    if (!modifier.procedural.empty()) {
      // Each procedural mask's tiles, found once: drawn over by the mask step and made into the
      // layer's tiles below (none for a mask that is 0 everywhere).
      const PositionTiles& mask_tiles = *in.mask_layout->mask_tiles;
      for (const ProceduralTexture& texture : modifier.procedural) {
        layer.within.push_back(is_zero_everywhere(texture)
                                   ? TileRects(mask_tiles.width(), mask_tiles.height(), mask_tiles.tile())
                                   : mask_tiles.rects_within(texture.bounds_min, texture.bounds_max));
      }
    }
    if (in.layout == nullptr || !in.layout->dilation) continue;
    if (layer.channel < 0 && layer.image_mask < 0) continue;  // no mask: every tile
    // Where the mask can be non-zero (a union's tiles, reached by the bilinear reads of a
    // smaller mask, times its image masks') and where it is 1 (where its image masks alone all are).
    const bool images_only = modifier.procedural.empty();
    TileSet& tiles = layer.tiles.emplace(in.size, in.size, DilationMap::tile_size, images_only);
    for (const TileRects& within : layer.within) {
      for (const TexelRect& r : within.rects()) {
        tiles.add_texels(r.x0 * in.mask_scale, r.y0 * in.mask_scale, r.x1 * in.mask_scale,
                         r.y1 * in.mask_scale);
      }
    }
    if (downscaled && !images_only) tiles = tiles.grown(1);  // a sampled texel reads its neighbours
    // A folded mask is 0 where any of its masks is, and 1 where all of them are.
    const auto for_each_image = [&](auto&& visit) {
      for (const ImageMaskRef ref : masks[layer.layer]) {
        if (ref < in.model_masks) {
          visit(in.layout->image_masks[static_cast<std::size_t>(ref)]);
        } else {
          for (const int image : folds[static_cast<std::size_t>(ref - in.model_masks)]) {
            visit(in.layout->image_masks[static_cast<std::size_t>(image)]);
          }
        }
      }
    };
    for_each_image([&](const ImageMaskTiles& image) { tiles.intersect(image.non_zero); });
    if (!images_only) continue;
    TileSet& full = layer.full.emplace(in.size, in.size, DilationMap::tile_size, true);
    for_each_image([&](const ImageMaskTiles& image) { full.intersect(image.full); });
  }
}

}  // namespace

Result<CoatPlan> plan_coat(const CoatPlanInput& in) {
  const std::size_t n = in.layers.size();
  if (in.image_masks.size() != n) return Error{"coat plan: image masks: not one list per layer"};
  if (in.size <= 0) return Error{"coat plan: size: " + std::to_string(in.size) + " (must be positive)"};
  if (in.mask_scale < 1 || in.size % in.mask_scale != 0) {
    return Error{"coat plan: mask scale: " + std::to_string(in.mask_scale) + " does not divide the size " +
                 std::to_string(in.size)};
  }
  bool procedural = false;
  for (std::size_t l = 0; l < n; ++l) {
    procedural = procedural || !in.layers[l].procedural.empty();
    for (const int image : in.image_masks[l]) {
      if (image < 0 || image >= in.model_masks) return Error{"coat plan: image masks: an index out of range"};
    }
  }
  if (procedural && (in.mask_layout == nullptr || !in.mask_layout->mask_tiles)) {
    return Error{"coat plan: the masks' size layout has no position tiles"};
  }
  const bool dilate = in.layout != nullptr && in.layout->dilation.has_value();
  if (dilate && in.layout->image_masks.size() != static_cast<std::size_t>(in.model_masks)) {
    return Error{"coat plan: the size layout's image mask tiles are not one per image mask"};
  }
  if (in.filter_slices < 1) return Error{"coat plan: filter slices: must be at least 1"};
  if (in.encode_slices < 0) return Error{"coat plan: encode slices: must not be negative"};

  CoatPlan plan;
  plan.size = in.size;
  plan.mask_size = in.size / in.mask_scale;
  plan.model_masks = in.model_masks;
  const bool downscaled = in.mask_scale != 1;

  // Image masks beyond what one draw multiplies by are folded into one first.
  std::vector<std::vector<ImageMaskRef>> masks(in.image_masks.begin(), in.image_masks.end());
  std::vector<std::vector<int>> folds_of(n);  // per layer: what its folded mask holds
  for (std::size_t l = 0; l < n; ++l) {
    if (masks[l].size() <= static_cast<std::size_t>(ProceduralPass::max_restricts)) continue;
    folds_of[l] = masks[l];
    masks[l] = {-1};  // renumbered per chunk below
  }

  // As many layers to a chunk as fit, in order.
  for (std::size_t begin = 0; begin < n || plan.chunks.empty();) {
    // A chunk's folded masks are numbered after the model's, in the order of its layers.
    const auto numbered = [&](std::size_t end) {
      std::vector<std::vector<ImageMaskRef>> refs = masks;
      int k = 0;
      for (std::size_t l = begin; l < end; ++l) {
        if (!folds_of[l].empty()) refs[l] = {in.model_masks + k++};
      }
      return refs;
    };
    std::size_t end = std::min(n, begin + 1);
    auto refs = numbered(end);
    std::optional<CoatChunk> chunk = make_chunk(in, refs, begin, end, downscaled);
    if (!chunk) {
      return Error{"texture variation: modifier " + std::to_string(begin) +
                   ": its masks need more texture units than one filter draw has (" +
                   std::to_string(in.limits.mask_units) + ")"};
    }
    while (end < n) {
      auto more_refs = numbered(end + 1);
      std::optional<CoatChunk> more = make_chunk(in, more_refs, begin, end + 1, downscaled);
      if (!more) break;
      ++end;
      chunk = std::move(more);
      refs = std::move(more_refs);
    }
    for (std::size_t l = begin; l < end; ++l) {
      if (!folds_of[l].empty()) chunk->folds.push_back(folds_of[l]);
    }
    add_tiles(in, refs, chunk->folds, *chunk, downscaled);
    plan.chunks.push_back(std::move(*chunk));
    begin = end;
    if (n == 0) break;
  }
  // Only the last chunk's filter dilates into the coat; earlier ones land in the spare.
  if (dilate) plan.chunks.back().filter_slices = in.filter_slices;

  for (std::size_t c = 0; c < plan.chunks.size(); ++c) {
    const CoatChunk& chunk = plan.chunks[c];
    for (std::size_t i = 0; i < chunk.layers.size(); ++i) {
      if (chunk.layers[i].draws_masks()) {
        plan.steps.push_back({CoatStep::Kind::masks, static_cast<int>(c), static_cast<int>(i), 0});
      }
    }
    for (int s = 0; s < chunk.filter_slices; ++s) {
      plan.steps.push_back({CoatStep::Kind::filter, static_cast<int>(c), 0, s});
    }
  }
  plan.steps.push_back({CoatStep::Kind::mipmaps, -1, 0, 0});
  for (int s = 0; s < in.encode_slices; ++s) plan.steps.push_back({CoatStep::Kind::encode, -1, 0, s});
  return plan;
}

}  // namespace herd::render
