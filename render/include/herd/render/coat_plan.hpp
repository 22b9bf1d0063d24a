#pragma once
// The plan of a coat: everything the TextureVariator decides on the CPU before it draws, made
// without a GL context (and so tested without one). The variator prepares, per texture size,
// a SizeLayout (from the position map it draws once), then for each coat a CoatPlan, and runs
// the plan's steps one at a time (texture_variator.cpp); nothing below touches GL.
//
// A coat is one path (seed 4.2):
//   - its enabled modifiers (layers) are cut into chunks of consecutive layers, as many to a
//     chunk as one colour filter draw takes (ColourFilterPass: its layers and mask units; the
//     TextureBlender's products per target);
//   - per chunk, each layer's whole mask is made ahead into a channel of an RGBA8 target, four
//     to a target: the union of its procedural masks (GL_MAX), drawn over the tiles within
//     their bounds only and multiplied by its image masks as it is drawn, or, for a layer of
//     image masks only, their product (one pass per target). A layer with a single image mask
//     (or, with masks made smaller than the coat, image masks only) reads it where it lies.
//     Masks made smaller than the coat hold the unions alone; the filter multiplies them by
//     their image masks at the coat's resolution;
//   - the chunk's filter draw, through the dilation map, shades each tile with only the layers
//     whose masks reach it, and reads no mask where a layer's is 1 throughout; the last chunk's
//     draw may be cut into slices (steps) of about equal tiles;
//   - the mip chain.
// Image masks beyond the ProceduralPass::max_restricts one draw multiplies by are first folded
// into one by the TextureBlender (its ceil((n − 1)/(m − 1)) passes).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"
#include "herd/render/dilation_pass.hpp"
#include "herd/render/image_io.hpp"
#include "herd/render/procedural_pass.hpp"
#include "herd/render/tile_set.hpp"
#include "herd/render/variation.hpp"

namespace herd::render {

/// Where one image mask is non-zero and where it is 1 at every texel, on the dilation map's
/// grid of a coat size.
struct ImageMaskTiles {
  TileSet non_zero;
  TileSet full;
};

/// What the plans of one coat size need of the model, computed once per size from its position
/// map (and kept by the PreparedModel).
struct SizeLayout {
  /// For the masks made at this size: per tile, the box of its bind-pose positions.
  std::optional<PositionTiles> mask_tiles;
  /// For coats of this size: the seam dilation (CPU side; the variator uploads it).
  std::optional<DilationMap> dilation;
  /// With the dilation: per image mask of the model (in order), its tiles.
  std::vector<ImageMaskTiles> image_masks;
};

/// The coverage (alpha ≥ 0.5, as 0 or 255) of a position map read back, for DilationMap.
[[nodiscard]] anim::Image coverage_of(const FloatImage& positions);

/// The tiles of one image mask (one channel, any size) on a coat size's dilation grid.
[[nodiscard]] ImageMaskTiles image_mask_tiles(const anim::Image& mask, int size);

/// What one filter draw and one pass take: the limits a chunk must fit.
struct CoatLimits {
  int layers_per_draw = 8;  ///< ColourFilterPass::layers_per_pass()
  int mask_units = 8;       ///< ColourFilterPass::mask_units()
};

/// An image mask as a plan names it: a mask of the model (index into its masks), or, at
/// model_masks + k, the chunk's k-th folded mask (CoatChunk::folds).
using ImageMaskRef = int;

/// One layer (modifier) of a chunk, as its masks are made and the filter reads it.
struct PlannedLayer {
  std::size_t layer = 0;  ///< index into the plan's layers
  float lightness = 0.0f;
  float saturation = 0.0f;
  /// ≥ 0: its whole mask is in channel `channel % 4` of the chunk's mask target `channel / 4`.
  int channel = -1;
  /// channel < 0: the image mask read where it lies (−1: no mask, the filter applies everywhere).
  ImageMaskRef image_mask = -1;
  /// Image masks the filter multiplies the mask by as it reads it.
  std::vector<ImageMaskRef> restrict_by;
  /// Image masks its union is multiplied by as it is drawn.
  std::vector<ImageMaskRef> draw_restrict;
  /// Per procedural mask, the tiles (of the mask size's PositionTiles) that its bounds reach.
  std::vector<TileRects> within;
  /// With a dilation: the tiles of the dilation grid outside which the mask is 0, and (image
  /// masks only) where it is 1 throughout.
  std::optional<TileSet> tiles;
  std::optional<TileSet> full;
  /// Whether its masks are drawn in a step of their own (it has procedural masks).
  [[nodiscard]] bool draws_masks() const { return !within.empty(); }
};

/// One mask target of a chunk (RGBA8 at the mask size): the channels it holds, and the products
/// of image masks written into it before the unions are drawn.
struct PlannedTarget {
  std::vector<ImageMaskRef> product_images;  ///< at most TextureBlender::max_products
  std::vector<std::uint8_t> product_uses;    ///< per image: the channels (bits) it multiplies
};

/// Layers that one filter draw applies, and what their masks need first.
struct CoatChunk {
  std::vector<PlannedLayer> layers;
  std::vector<PlannedTarget> targets;
  /// Image masks folded into one by the TextureBlender before anything else (at the coat size).
  std::vector<std::vector<int>> folds;
  int filter_slices = 1;  ///< steps of its filter draw
};

/// One step of a coat's job.
struct CoatStep {
  enum class Kind : std::uint8_t { masks, filter, mipmaps, encode };
  Kind kind = Kind::masks;
  int chunk = 0;  ///< −1 for the mipmaps and the encoding
  int layer = 0;  ///< masks: the layer of the chunk
  int slice = 0;  ///< filter, encode: the slice
};

/// A coat's whole plan: its chunks and its steps in order.
struct CoatPlan {
  int size = 0;       ///< the coat's size
  int mask_size = 0;  ///< the procedural masks' size (size / mask scale)
  int model_masks = 0;
  std::vector<CoatChunk> chunks;
  std::vector<CoatStep> steps;
  /// Whether step `s` is the first of its chunk (which then makes the chunk's targets).
  [[nodiscard]] bool starts_chunk(std::size_t s) const {
    return steps[s].chunk >= 0 && (s == 0 || steps[s - 1].chunk != steps[s].chunk);
  }
};

/// What a plan is made from.
struct CoatPlanInput {
  std::span<const TextureModifier> layers;        ///< the enabled modifiers, in order
  std::span<const std::vector<int>> image_masks;  ///< per layer: its image masks (model indices)
  int model_masks = 0;                            ///< image masks of the model
  int size = 0;
  int mask_scale = 1;  ///< procedural masks at size / mask_scale (must divide it)
  const SizeLayout* mask_layout =
      nullptr;  ///< the mask size's (with mask_tiles) when a layer has procedural masks
  const SizeLayout* layout = nullptr;  ///< the coat size's (with dilation and image_masks) when dilating
  int filter_slices = 1;               ///< steps of the last chunk's filter draw (with a dilation)
  /// Steps that encode the finished coat into a compressed one, after the mipmaps (0: the coat
  /// stays RGBA8). Slice k of n encodes the k-th n-th of level 0's block rows, the last one the
  /// smaller levels too.
  int encode_slices = 0;
  CoatLimits limits;
};

/// Plans a coat. An Error for inputs that break the contract above (a missing layout, a mask
/// scale that does not divide the size, image mask indices out of range).
[[nodiscard]] Result<CoatPlan> plan_coat(const CoatPlanInput& input);

}  // namespace herd::render
