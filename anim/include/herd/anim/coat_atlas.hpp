#pragma once
// One coat for a model drawn with several textures. herd makes one coat a horse: one layer of
// the crowd renderer's texture array, one variation job, one PNG. A character exported with a
// texture per mesh (body, head, clothes) would otherwise have only its first texture varied.
// pack_coat_atlas() puts each distinct base-colour texture into a cell of one square atlas and
// moves each primitive's UVs into its texture's cell, so every texture is varied with the coat.

#include <string>
#include <vector>

#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"

namespace herd::anim {

/// The largest atlas edge pack_coat_atlas() makes: the coat sizes every command accepts.
inline constexpr int max_atlas_size = 4096;

/// What pack_coat_atlas() did.
struct CoatAtlas {
  int textures = 0;  ///< distinct textures packed (0 when the model had fewer than two to pack)
  int cells = 0;     ///< cells a side
  int size = 0;      ///< the atlas edge in texels
};

/// `image` resampled to width × height: the mean of the source texels under each texel where it
/// shrinks, bilinear where it grows.
[[nodiscard]] Image resize_image(const Image& image, int width, int height);

/// Packs the base-colour textures of `model`'s primitives, when there are two or more distinct
/// ones, into one square atlas: cells of equal size in a grid (the first texture at the top
/// left, then along rows), each texture resized to its cell, the atlas edge the power of two that
/// holds the largest texture at full size, at most `max_size`. The atlas replaces the first
/// texture in model.images (the other packed images are removed and the materials renumbered),
/// every material that drew a packed texture draws the atlas, and each primitive's UVs move into
/// its texture's cell. The model's masks (made for the first texture, the coat's) move into the
/// first cell, zero elsewhere. A texture whose primitives' UVs leave 0..1 (a tiling texture)
/// cannot share a cell: it stays as it is (drawn, not varied), with one line in `warnings`.
/// Channels: the most of any packed texture. Error when `max_size` is not in 1..max_atlas_size.
[[nodiscard]] Result<CoatAtlas> pack_coat_atlas(Model& model, int max_size = max_atlas_size,
                                                std::vector<std::string>* warnings = nullptr);

}  // namespace herd::anim
