#pragma once
// Compressed coat layers (issue 18, seed ch. 8: the generated textures compressed): a finished
// coat (RGBA8 with its mip chain) encoded on the GPU, level by level, into a layer of a
// block-compressed texture array. A compute shader writes each 4 × 4 block's bits into an
// integer texture of the level's blocks (rg32ui for BC1, rgba32ui for BC7: a texel a block), and
// glCopyImageSubData moves them into the compressed level (same block size, compatible copies
// of GL 4.3). Only the colour is encoded: a coat's alpha is its chart coverage, which nothing
// samples.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string_view>
#include <utility>

#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"
#include "herd/render/gl.hpp"
#include "herd/render/resource_manager.hpp"

namespace herd::render {

/// How a live horse keeps its coat.
enum class CoatFormat : std::uint8_t {
  rgba8,  ///< uncompressed, 4 bytes a texel
  bc1,    ///< GL_COMPRESSED_RGB_S3TC_DXT1_EXT, 0.5 byte a texel
  bc7,    ///< GL_COMPRESSED_RGBA_BPTC_UNORM, 1 byte a texel
};

/// "rgba8", "bc1", "bc7".
[[nodiscard]] std::string_view to_string(CoatFormat format);
/// The format named `name` (as to_string() spells it), nothing for another name.
[[nodiscard]] std::optional<CoatFormat> coat_format_named(std::string_view name);
/// The GL internal format of a layer in `format`.
[[nodiscard]] std::uint32_t gl_internal_format(CoatFormat format);
/// The resource manager's format of a finished coat in `format` (a pooled target of it holds a
/// coat ready for CrowdRenderer::set_layer()).
[[nodiscard]] TextureFormat texture_format(CoatFormat format);
/// Its sRGB twin (the same bits, sampled as sRGB-encoded colour, as the crowd renderer's coats are).
[[nodiscard]] std::uint32_t gl_srgb_internal_format(CoatFormat format);
/// Bytes of one level of `width` × `height` in `format` (blocks round up).
[[nodiscard]] std::size_t level_bytes(int width, int height, CoatFormat format);
/// Bytes of one size² coat with its full mip chain in `format`.
[[nodiscard]] std::size_t coat_bytes(int size, CoatFormat format);
/// Mip levels of a full chain of size² (log2(size) + 1).
[[nodiscard]] int mip_levels(int size);

/// A 2D array texture of `layers` size² layers in `format` with every mip level (for the
/// encoder's destination; rgba8 layers take coats by copy). Needs a current GL context.
[[nodiscard]] gl::Texture create_coat_layers(int size, CoatFormat format, int layers);

/// Level `level` of layer `layer` of a coat array (create_coat_layers()) of size², decoded by
/// GL to RGBA8 (alpha as stored: 255 for BC1, BC7's encoded alpha).
[[nodiscard]] Result<anim::Image> read_coat_layer(std::uint32_t layers, int size, int level, int layer);

/// The PSNR (dB) of the colour of `decoded` against `coat` (RGBA8 of the same size) over the
/// texels where the coat's alpha is 255 (its charts), pooled over every coat given; 99 for no
/// error, 0 when no texel counts.
[[nodiscard]] double chart_psnr(std::span<const anim::Image> coats, std::span<const anim::Image> decoded);

/// Encodes coats into compressed layers. Needs a current GL context.
class CoatEncoder {
 public:
  /// Compiles the BC1 and BC7 encoders.
  [[nodiscard]] static Result<CoatEncoder> create();

  /// Encodes level `level` of `source` (an RGBA8 texture with that level) into level `level` of
  /// `destination`: layer `layer` of a 2D array texture, or a 2D texture (`layer` 0), of
  /// gl_internal_format(`format`) or its sRGB twin (bc1 or bc7) whose level has the same size.
  /// An Error for rgba8 (nothing to encode).
  [[nodiscard]] Status encode_level(std::uint32_t source, int level, int size, CoatFormat format,
                                    std::uint32_t destination, int layer) const;
  /// encode_level() for the block rows first_row .. first_row + rows of the level only (a level's
  /// encoding spread over several calls; the rows outside are left as they are).
  [[nodiscard]] Status encode_rows(std::uint32_t source, int level, int size, CoatFormat format,
                                   std::uint32_t destination, int layer, int first_row, int rows) const;
  /// Every level of a size² coat, in turn.
  [[nodiscard]] Status encode(std::uint32_t source, int size, CoatFormat format, std::uint32_t destination,
                              int layer) const;

 private:
  CoatEncoder() = default;
  // The integer texture of one level's blocks, made on first use per size and format and kept
  // (a few hundred kilobytes at 1024²; reused by every coat).
  std::uint32_t blocks_for(int width, int height, CoatFormat format) const;
  gl::Program bc1_;
  gl::Program bc7_;
  gl::Buffer small_level_;  // the one block of a level under 4², on its way into the layer
  mutable std::map<std::pair<int, int>, gl::Texture> blocks_;  // by (blocks across, format)
};

}  // namespace herd::render
