#pragma once
// Pass (d): the colour filter of seed ch. 2 applied through a mask, several modifiers fused into
// one pass where the texture units allow. CPU reference functions mirror colour_filter.frag.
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
#include "herd/render/gl.hpp"
#include "herd/render/dilation_pass.hpp"
#include "herd/render/resource_manager.hpp"
#include "herd/render/texture_blender.hpp"
#include "herd/render/tile_set.hpp"
#include "herd/render/uv_mesh.hpp"

namespace herd::render {

/// RGB in [0, 1] to HSV (hue in [0, 1), saturation, value).
[[nodiscard]] glm::vec3 rgb_to_hsv(glm::vec3 rgb);
/// HSV back to RGB.
[[nodiscard]] glm::vec3 hsv_to_rgb(glm::vec3 hsv);
/// The filter alone (no mask): brightness/contrast from lightness, then saturation in HSV.
[[nodiscard]] glm::vec3 colour_filter(glm::vec3 rgb, float lightness, float saturation);
/// The filter through a mask value: mix(rgb, colour_filter(rgb, ...), mask).
[[nodiscard]] glm::vec3 colour_filter_masked(glm::vec3 rgb, float lightness, float saturation, float mask);

/// One filter of a chain: its parameters and its mask (a texture sampled by red; 0 = no mask,
/// the filter applies everywhere).
struct FilterLayer {
  float lightness = 0.0f;
  float saturation = 0.0f;
  std::uint32_t mask_texture = 0;
};

/// A filter whose mask is blended inside the filter pass: the TextureBlender's single pass over
/// `masks` (unite-first; max, then multiply; rounded to 8 bits as its r8 target does when there
/// are two or more), without a target of its own. No masks: the filter applies everywhere.
/// A mask whose texture is the pass's source is read with the source, no fetch of its own (the
/// coat mask kept in the base texture's alpha, say).
struct FusedFilterLayer {
  float lightness = 0.0f;
  float saturation = 0.0f;
  std::vector<BlendInput> masks;
};

/// A filter of a chain whose mask was made ahead (ColourFilterPass::apply_packed()): a channel
/// of a texture, 0 where the filter leaves the colour and 1 where it applies.
struct PackedFilterLayer {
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

/// The mask units ColourFilterPass::apply_packed() binds for `layers`: one per layer and one per
/// image mask a layer is multiplied by (at most ColourFilterPass::mask_units()).
[[nodiscard]] std::size_t packed_units(std::span<const PackedFilterLayer> layers);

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
  /// Distinct mask textures one apply_fused() call takes: texture_units − 2.
  [[nodiscard]] int mask_units() const { return mask_units_; }

  /// Clears `target` to 0, then draws `mesh` in UV space sampling `source` at each texel's uv and
  /// applying `layers` in order (at most layers_per_pass()); writes alpha 1 on the charts.
  /// An Error only if the shader variant for this combination fails to build.
  [[nodiscard]] Status apply(const UvMesh& mesh, std::uint32_t source, std::span<const FilterLayer> layers,
                             const RenderTarget& target) const;

  /// The same, drawn full-screen (no mesh to set up): every texel is filtered and its alpha is
  /// taken from `coverage` (a position map of the target's size).
  [[nodiscard]] Status apply_full_screen(std::uint32_t coverage, std::uint32_t source,
                                         std::span<const FilterLayer> layers, const RenderTarget& target) const;

  /// Full-screen, with each layer's masks blended in the pass (at most layers_per_pass() layers,
  /// mask_units() distinct textures). With `dilation` (a GPU map of the target's size), every
  /// texel is computed at the texel the map names, so the margin comes out dilated and alpha is
  /// the map's coverage (texels past the margin stay 0; `coverage` is not read, 0 will do);
  /// without, alpha is `coverage`'s (a position map of the target's size).
  /// With a dilation map and split tiles the draw can be made in `slices` calls (slice 0 ..
  /// slices − 1, in order, the same arguments otherwise): slice 0 clears the target, each slice
  /// draws its share of the interior and edge tiles and the last also the margin. The texels
  /// are the same as from one call; a caller spreads the work over frames this way. Otherwise
  /// `slices` must be 1.
  [[nodiscard]] Status apply_fused(std::uint32_t coverage, const DilationMap* dilation, std::uint32_t source,
                                   std::span<const FusedFilterLayer> layers, const RenderTarget& target,
                                   int slice = 0, int slices = 1) const;
  /// apply_fused() for a chain whose masks were made ahead, one channel of a texture each (at
  /// most layers_per_pass() layers). apply_fused() compiles a program per combination of masks;
  /// this one per number of layers (and variant, and whether each mask is fetched, sampled or
  /// not read), which keeps a crowd of different recipes to a handful of programs. With a
  /// dilation map, each live tile is shaded only with the layers whose tiles reach it (hold a
  /// texel it reads through the map), reading no mask where the layer's is full: a layer costs
  /// nothing where its mask is 0, and the filter alone where it is 1. The same slices and
  /// dilation.
  [[nodiscard]] Status apply_packed(std::uint32_t coverage, const DilationMap* dilation, std::uint32_t source,
                                    std::span<const PackedFilterLayer> layers, const RenderTarget& target,
                                    int slice = 0, int slices = 1) const;
  /// Whether apply_fused() can be sliced with this map (a map, split tiles).
  [[nodiscard]] bool can_slice(const DilationMap* dilation) const { return dilation != nullptr && split_tiles_; }

  /// With a dilation map, draw its interior tiles with a variant that reads no map (on by
  /// default; the output is the same either way).
  void set_split_tiles(bool split) { split_tiles_ = split; }
  /// With split tiles, fill the margin-only tiles by copying the texels just filtered (after a
  /// texture barrier) instead of filtering their source texels again (on by default; the same
  /// output).
  void set_gather_margin(bool gather) { gather_margin_ = gather; }
  /// Programs compiled so far (each variant and combination in use, kept for the pass's life).
  [[nodiscard]] std::size_t programs_built() const { return programs_.size(); }

 private:
  ColourFilterPass() = default;
  Status draw(const UvMesh* mesh, std::uint32_t coverage, const DilationMap* dilation, std::uint32_t source,
              std::span<const FusedFilterLayer> layers, const RenderTarget& target, int slice, int slices) const;
  Status draw_packed(std::uint32_t coverage, const DilationMap* dilation, std::uint32_t source,
                     std::span<const PackedFilterLayer> layers, const RenderTarget& target, int slice,
                     int slices) const;
  // The program of a variant ('M' mesh, 'S' screen, 'D' dilated through the map, 'I' interior
  // tiles, 'G' margin gather, which reads no mask) for these reads, built on first use.
  // `key` and `defines` say how the source and masks are read; `mask_units` samplers exist.
  Result<const gl::Program*> program(char variant, const std::string& key, const std::string& defines,
                                     int mask_units) const;
  // Binds the target, clears it on a first slice of a tiled draw, binds the source and the
  // coverage or map.
  void begin_draw(const RenderTarget& target, std::uint32_t source, std::uint32_t coverage_or_map, bool clear) const;
  // Programs by variant key (how each input is read, which layers exist), built on first use.
  mutable std::map<std::string, gl::Program> programs_;
  gl::VertexArray empty_;
  gl::Buffer quad_buffer_;  // draw_packed()'s tiles, re-specified per draw
  gl::VertexArray quad_array_;
  int layers_per_pass_ = 0;
  int mask_units_ = 0;
  bool split_tiles_ = true;
  bool gather_margin_ = true;
};

}  // namespace herd::render
