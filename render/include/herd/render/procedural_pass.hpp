#pragma once
// Pass (a): procedural masks rendered in UV space (seed 3, 4.2.1). The mesh is drawn once per size
// into a position map (its vertices at 2·uv − 1, each texel its interpolated bind-pose position),
// and every mask evaluates its noise (noise.hpp) at the map's texels, over the tiles its bounds
// reach. Several masks go into one target with GL_MAX blending, which is their union exactly as
// the TextureBlender's unite computes it, without a target per mask.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "herd/anim/result.hpp"
#include "herd/render/gl.hpp"
#include "herd/render/image_io.hpp"
#include "herd/render/resource_manager.hpp"
#include "herd/render/tile_set.hpp"
#include "herd/render/uv_mesh.hpp"
#include "herd/render/variation.hpp"

namespace herd::render {

/// The tiles of a position map (xyz = bind-pose position, a ≥ 0.5 = covered) with, per tile, the
/// bounding box of its covered texels' positions: a mask then shades only the tiles whose box
/// meets its bounds (everywhere else it is 0), instead of a whole scissor rectangle.
class PositionTiles {
 public:
  /// From a position map read back (4 channels), in tiles of `tile` × `tile` texels.
  [[nodiscard]] static Result<PositionTiles> create(const FloatImage& positions, int tile = 16);

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] int tile() const { return tile_; }
  /// Tiles holding at least one covered texel.
  [[nodiscard]] std::size_t covered_tiles() const;
  /// Rectangles covering the covered tiles whose box overlaps the box [lo, hi]: where a mask of
  /// those bounds drawn over them can be non-zero.
  [[nodiscard]] TileRects rects_within(glm::vec3 lo, glm::vec3 hi) const;

 private:
  PositionTiles() = default;
  int width_ = 0;
  int height_ = 0;
  int tile_ = 0;
  int tiles_x_ = 0;
  int tiles_y_ = 0;
  static constexpr int block_tiles = 16;  // tiles of a row per block
  [[nodiscard]] std::size_t blocks_x() const {
    return static_cast<std::size_t>((tiles_x_ + block_tiles - 1) / block_tiles);
  }
  std::vector<glm::vec3> lo_;  // per tile; lo > hi when no texel of the tile is covered
  std::vector<glm::vec3> hi_;
  std::vector<glm::vec3> row_lo_;  // per row of tiles, the box of its tiles' boxes
  std::vector<glm::vec3> row_hi_;
  std::vector<glm::vec3> block_lo_;  // per block of block_tiles tiles of a row, the same
  std::vector<glm::vec3> block_hi_;
};

/// Renders procedural masks into single-channel targets. Needs a current GL context.
class ProceduralPass {
 public:
  /// Compiles the pass's shaders; an Error carries the compiler's message.
  [[nodiscard]] static Result<ProceduralPass> create();

  /// Draws the union (max) of `textures` into `target` from a position map of its size (xyz =
  /// bind-pose position, a = coverage; see PositionMapPass), each mask shading only the tiles of
  /// `tiles` (made from that map) that reach its bounds (it is 0 everywhere else). Masks that are
  /// 0 everywhere (is_zero_everywhere()) are skipped, and masks of frequency 0 evaluate no noise
  /// per texel (theirs is constant_noise()). Returns the number of texels shaded.
  /// With `channel` ≥ 0 the target is not cleared and only that channel is written (the caller
  /// clears it once): several unions share one RGBA target, a channel each.
  /// With `restrict_by` (at most max_restricts image masks, read by red: fetched when they all
  /// have the target's size, else sampled at each texel's centre), the union rounded to 8 bits
  /// is multiplied by each: the TextureBlender's mask of a modifier with procedural and image
  /// masks, made over the union's tiles only. `within`, when given, holds each texture's
  /// tiles.rects_within() of its bounds, which the caller has already (else they are found here).
  /// An Error only if that variant of the shader fails to build.
  [[nodiscard]] Result<std::size_t> render_tiles(std::uint32_t positions, const PositionTiles& tiles,
                                                 std::span<const ProceduralTexture> textures,
                                                 const RenderTarget& target, int channel = -1,
                                                 std::span<const std::uint32_t> restrict_by = {},
                                                 std::span<const TileRects> within = {}) const;

  /// Image masks render_tiles() multiplies by at most.
  static constexpr int max_restricts = 4;

 private:
  ProceduralPass() = default;
  struct Program {
    gl::Program program;
    int frequency = -1, displacement = -1, threshold = -1, sharpness = -1, distortion = -1;
    int bounds_min = -1, bounds_max = -1, bounds_falloff = -1, constant_noise = -1;
  };
  static Program locate(gl::Program program);
  static void set(const Program& program, const ProceduralTexture& texture);
  // By variant(): [0] plain, [1] distorted (the second noise only where it is needed), [2] the
  // constant noise of frequency 0 (no noise evaluated per texel).
  static int variant(const ProceduralTexture& texture);
  static std::string_view variant_defines(int variant);
  Program tiled_[3];
  // Tiled with image masks to multiply by: [fetched][variant][count − 1], built on first use.
  mutable Program restricted_[2][3][max_restricts];
  gl::Buffer quad_buffer_;  // render_tiles()'s quads, re-specified per call
  gl::VertexArray quad_array_;
};

/// A mesh's bind-pose positions rasterised in UV space into an rgba32f target (alpha = 1 on the
/// charts, 0 elsewhere): drawn once per size, read by the full-screen passes.
class PositionMapPass {
 public:
  [[nodiscard]] static Result<PositionMapPass> create();
  /// Clears `target` (rgba32f) to 0 and draws the mesh's positions into it.
  void render(const UvMesh& mesh, const RenderTarget& target) const;

 private:
  PositionMapPass() = default;
  gl::Program program_;
};

/// Writes raw simplex noise into a float target: texel (x, y) gets snoise(origin + x·step_x +
/// y·step_y). For checking the GLSL noise against simplex_noise().
class NoiseProbe {
 public:
  [[nodiscard]] static Result<NoiseProbe> create();
  /// Renders into `target` (use an r32f one to keep full precision).
  void render(const RenderTarget& target, glm::vec3 origin, glm::vec3 step_x, glm::vec3 step_y) const;

 private:
  NoiseProbe() = default;
  gl::Program program_;
  gl::VertexArray empty_;
  int origin_ = -1, step_x_ = -1, step_y_ = -1;
};

}  // namespace herd::render
