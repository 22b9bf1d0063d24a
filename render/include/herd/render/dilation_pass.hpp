#pragma once
// Pass (b): seam dilation (seed 4.2.1). Coverage is the alpha channel (≥ 0.5: inside a UV chart,
// as the colour-filter pass writes it). Each iteration gives every uncovered texel that has
// covered neighbours (8-neighbourhood) the mean of their colours and marks it covered; covered
// texels never change. N iterations fill every texel within N texels (Chebyshev) of a chart, so
// mip level k samples no uncovered texel across a seam while N ≥ 2^k (8 → levels down to 1/8).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"
#include "herd/render/gl.hpp"
#include "herd/render/resource_manager.hpp"
#include "herd/render/tile_set.hpp"

namespace herd::render {

/// Default iterations: enough for mip levels down to 1/8 of the size (128² from 1024²).
inline constexpr int default_dilation_iterations = 8;

/// CPU reference: `iterations` dilation steps over an RGBA8 image (alpha = coverage), with the
/// GPU's arithmetic (mean in float, rounded to 8 bits).
[[nodiscard]] anim::Image dilate_reference(const anim::Image& rgba, int iterations);

/// The precomputed seam dilation of one chart layout and size: for every uncovered texel within
/// `margin` texels (Chebyshev) of a chart, the covered texel nearest to it within that window
/// (Euclidean; ties go to the first in row order), whose colour it takes. Dilating a texture is then one
/// gather (one fetch of this map, one of the colour) instead of `margin` iterations, and a pass that computes
/// texels (the colour filter) can evaluate a margin texel at its source texel, dilating for free.
/// Covered texels map to themselves; the filled band is the iterative dilation's (same margin).
class DilationMap {
 public:
  /// Texels marked this way are beyond the margin: they stay uncovered.
  static constexpr std::uint16_t beyond = 0xffff;

  /// From a coverage image (its last channel ≥ 128 = covered); CPU only.
  [[nodiscard]] static Result<DilationMap> compute(const anim::Image& coverage, int margin);
  /// compute(), then upload(). Needs a current GL context.
  [[nodiscard]] static Result<DilationMap> create(const anim::Image& coverage, int margin);
  /// Uploads the map as an rg16ui texture (x, y of the source texel; x = beyond past the margin)
  /// and its live tiles' quads, for the GPU passes. Needs a current GL context.
  void upload();

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] int margin() const { return margin_; }
  /// The rg16ui texture (0 before upload()).
  [[nodiscard]] std::uint32_t texture() const { return texture_.id(); }
  /// The source texel of (x, y) as x + y·width; -1 beyond the margin.
  [[nodiscard]] long source(int x, int y) const;
  /// Uncovered texels the map fills.
  [[nodiscard]] std::size_t filled() const { return filled_; }
  /// Applies the map to an RGBA8 image of its size (what the colour filter's dilation does).
  [[nodiscard]] anim::Image apply(const anim::Image& rgba) const;
  /// Tiles (16 × 16 texels) holding a covered or filled texel: a pass that writes the dilated
  /// texture needs to draw only these, on a target cleared to 0.
  [[nodiscard]] std::size_t live_tiles() const { return live_tiles_; }

  /// The kinds of live tiles: a pass can skip the map where it knows the answer.
  enum class TileKind : std::uint8_t {
    interior,  ///< every texel covered: each maps to itself
    edge,      ///< covered and uncovered texels: the map is needed
    margin,    ///< no covered texel, some filled: every texel there takes another tile's colour
  };
  /// Live tiles of one kind; the three add up to live_tiles().
  [[nodiscard]] std::size_t live_tiles(TileKind kind) const { return kind_tiles_[static_cast<int>(kind)]; }
  /// Draws the live tiles of one kind (attribute 0, normalised device coordinates; program and
  /// target bound; after upload()); with `slices` > 1 only slice `slice` of them (the slices
  /// are disjoint and together cover the kind).
  void draw_live_tiles(TileKind kind, std::size_t slice = 0, std::size_t slices = 1) const;
  /// The tiles' size in texels, and the grid.
  static constexpr int tile_size = 16;
  [[nodiscard]] int tiles_x() const { return (width_ + tile_size - 1) / tile_size; }
  [[nodiscard]] int tiles_y() const { return (height_ + tile_size - 1) / tile_size; }
  /// Whether tile (tx, ty) is live, and its kind then.
  [[nodiscard]] bool live(int tx, int ty) const { return kind_of(tx, ty) >= 0; }
  [[nodiscard]] TileKind kind(int tx, int ty) const { return static_cast<TileKind>(kind_of(tx, ty)); }

 private:
  DilationMap() = default;
  // The live tiles' kinds and rectangles, from the map.
  void classify_tiles();
  [[nodiscard]] int kind_of(int tx, int ty) const {
    return tile_kinds_.empty() ? -1 : tile_kinds_[static_cast<std::size_t>(ty) * tiles_x() + tx];
  }
  std::vector<std::uint16_t> texels_;    // x, y per texel
  std::vector<std::int8_t> tile_kinds_;  // per tile, row-major: its TileKind, −1 when not live
  gl::Texture texture_;
  gl::Buffer tile_vertices_;  // quads of rectangles covering the live tiles, by kind
  gl::VertexArray tile_array_;
  std::size_t live_tiles_ = 0;
  std::size_t kind_tiles_[3] = {0, 0, 0};
  std::vector<TexelRect> kind_rects_[3];   // per kind: its rectangles, one quad each in that order
  std::size_t kind_first_[3] = {0, 0, 0};  // per kind: its first quad
  int width_ = 0;
  int height_ = 0;
  int margin_ = 0;
  std::size_t filled_ = 0;
};

/// Runs dilation iterations on the GPU (the iterative rule; the colour filter dilates a coat
/// through a DilationMap instead). Needs a current GL context.
class DilationPass {
 public:
  [[nodiscard]] static Result<DilationPass> create();

  /// Dilates `source`'s texture `iterations` times, ping-ponging between `source` and `spare`
  /// (same size and format); returns 0 if the result ended in `source`, 1 if in `spare`.
  int run(const RenderTarget& source, const RenderTarget& spare, int iterations) const;

 private:
  DilationPass() = default;
  gl::Program program_;
  gl::VertexArray empty_;
};

}  // namespace herd::render
