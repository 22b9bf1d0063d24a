#pragma once
// Pass (d): the colour filter of seed ch. 2 applied through masks made ahead, several modifiers
// in one pass where the texture units allow. CPU reference functions mirror colour_filter.frag.
//   brightness = 0.25·lightness, contrast = 0.40·lightness + 1,
//   c' = clamp((c − 0.5)·contrast + 0.5 + brightness), then S' = clamp(S + saturation) in HSV,
//   out = mix(c, filtered, mask).

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "herd/anim/result.hpp"
#include "herd/render/dilation_pass.hpp"
#include "herd/render/gl.hpp"
#include "herd/render/resource_manager.hpp"
#include "herd/render/tile_set.hpp"

namespace herd::render {

/// RGB in [0, 1] to HSV (hue in [0, 1), saturation, value).
[[nodiscard]] glm::vec3 rgb_to_hsv(glm::vec3 rgb);
/// HSV back to RGB.
[[nodiscard]] glm::vec3 hsv_to_rgb(glm::vec3 hsv);
/// The filter alone (no mask): brightness/contrast from lightness, then saturation in HSV.
[[nodiscard]] glm::vec3 colour_filter(glm::vec3 rgb, float lightness, float saturation);
/// The filter through a mask value: mix(rgb, colour_filter(rgb, ...), mask).
[[nodiscard]] glm::vec3 colour_filter_masked(glm::vec3 rgb, float lightness, float saturation, float mask);

/// One filter of a chain, its mask made ahead (ColourFilterPass::apply()): a channel of a
/// texture, 0 where the filter leaves the colour and 1 where it applies.
struct FilterLayer {
  float lightness = 0.0f;
  float saturation = 0.0f;
  std::uint32_t mask = 0;  ///< the texture holding the mask; 0: no mask, the filter applies everywhere
  int channel = 0;         ///< its channel, 0..3
  /// The tiles (of the dilation map's grid) outside which the mask is 0; nullptr: anywhere.
  const TileSet* tiles = nullptr;
  /// Tiles of the same grid where the mask is 1 at every texel: no mask to read there.
  const TileSet* full = nullptr;
  /// Image masks (red) the mask is multiplied by as it is read, the product rounded to 8 bits
  /// as the TextureBlender's target would round it: a union made at a smaller size meets its
  /// image masks at the output's resolution. Empty: the mask is read as it is. Needs a mask.
  std::vector<std::uint32_t> restrict_by{};
};

/// The mask units ColourFilterPass::apply() binds for `layers`: one per layer and one per image
/// mask a layer is multiplied by (at most ColourFilterPass::mask_units()).
[[nodiscard]] std::size_t mask_units_of(std::span<const FilterLayer> layers);

/// Applies a chain of filters in one draw. Needs a current GL context.
class ColourFilterPass {
 public:
  /// Most layers one pass takes (uniform array size in the shader).
  static constexpr int max_layers = 8;

  /// Compiles the shader; `texture_units` (at least 3) bounds the layers per pass (one unit is
  /// the source, one the coverage).
  [[nodiscard]] static Result<ColourFilterPass> create(int texture_units);

  /// Layers one apply() call takes: min(max_layers, texture_units − 2).
  [[nodiscard]] int layers_per_pass() const { return layers_per_pass_; }
  /// Mask textures one apply() call binds: texture_units − 2.
  [[nodiscard]] int mask_units() const { return mask_units_; }

  /// Filters `source` into `target` through `layers` (at most layers_per_pass(), their masks in
  /// at most mask_units() textures), drawn full-screen. A program is compiled per number of
  /// layers a tile meets (and variant, and whether each mask is fetched, sampled or not read),
  /// which keeps a crowd of different recipes to a handful of programs.
  /// With `dilation` (a GPU map of the target's size), every texel is computed at the texel the
  /// map names, so the margin comes out dilated and alpha is the map's coverage (texels past
  /// the margin stay 0; `coverage` is not read, 0 will do), and each live tile is shaded only
  /// with the layers whose tiles reach it (hold a texel it reads through the map), reading no
  /// mask where the layer's is full: a layer costs nothing where its mask is 0, and the filter
  /// alone where it is 1. Interior tiles read no map, and margin-only tiles are copied from the
  /// texels just filtered (after a texture barrier). The draw can then be made in `slices`
  /// calls (slice 0 .. slices − 1, in order, the same arguments otherwise): slice 0 clears the
  /// target, each slice draws its share of the tiles and the last also the margin. The texels
  /// are the same as from one call; a caller spreads the work over frames this way.
  /// Without a map, every texel is filtered, alpha is `coverage`'s (a position map of the
  /// target's size), and `slices` must be 1. An Error only if a program fails to build.
  [[nodiscard]] Status apply(std::uint32_t coverage, const DilationMap* dilation, std::uint32_t source,
                             std::span<const FilterLayer> layers, const RenderTarget& target, int slice = 0,
                             int slices = 1) const;
  /// Whether apply() can be sliced with this map.
  [[nodiscard]] bool can_slice(const DilationMap* dilation) const { return dilation != nullptr; }
  /// Programs compiled so far (each variant and combination in use, kept for the pass's life).
  [[nodiscard]] std::size_t programs_built() const { return programs_.size(); }

 private:
  ColourFilterPass() = default;
  // The program of a variant ('S' full-screen, 'D' dilated through the map, 'I' interior
  // tiles, 'G' margin gather, which reads no mask) for these reads, built on first use.
  // `key` and `defines` say how the source and masks are read; `mask_units` samplers exist.
  Result<const gl::Program*> program(char variant, const std::string& key, const std::string& defines,
                                     int mask_units) const;
  // Binds the target, clears it on a first slice of a tiled draw, binds the source and the
  // coverage or map.
  void begin_draw(const RenderTarget& target, std::uint32_t source, std::uint32_t coverage_or_map,
                  bool clear) const;
  // Programs by variant key (how each input is read, which layers exist), built on first use.
  mutable std::map<std::string, gl::Program> programs_;
  gl::VertexArray empty_;
  gl::Buffer quad_buffer_;  // apply()'s tiles, re-specified per draw
  gl::VertexArray quad_array_;
  int layers_per_pass_ = 0;
  int mask_units_ = 0;
};

}  // namespace herd::render
