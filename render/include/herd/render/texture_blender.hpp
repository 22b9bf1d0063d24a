#pragma once
// Pass (c): the TextureBlender (seed 4.2.2, blend()). Combines n single-channel masks into one
// in ceil((n − 1)/(m − 1)) passes with m texture units, ping-ponging two targets: the first pass
// folds m inputs, each later pass the previous result plus m − 1 new inputs.
//
// How masks combine: procedural masks unite with max (idempotent, keeps each spot's own profile,
// and equal to the GL_MAX blending the procedural pass uses to fuse masks), image masks restrict
// by multiplication (for 0/1 masks the same as min, and soft edges compose). The mask is
// (max of the unite inputs, or 1 if there are none) × (product of the restrict inputs); the
// blender orders unite inputs first, so one running value per texel carries it across passes.

#include <cstdint>
#include <span>
#include <vector>

#include "herd/anim/result.hpp"
#include "herd/render/gl.hpp"
#include "herd/render/resource_manager.hpp"

namespace herd::render {

/// How a mask joins the others.
enum class MaskRole : std::uint8_t {
  unite,     ///< procedural: the union (max)
  restrict,  ///< image mask: the intersection (multiply)
};

/// One mask to blend: a texture sampled by its red channel.
struct BlendInput {
  std::uint32_t texture = 0;
  MaskRole role = MaskRole::unite;
  /// The channel holding the mask (0 = red). Only the colour filter's fused blend reads other
  /// channels; the TextureBlender reads red.
  int channel = 0;
};

/// Passes needed for n inputs with m units: 0 for n ≤ 1, else ceil((n − 1)/(m − 1)); m ≥ 2.
[[nodiscard]] int blend_pass_count(int inputs, int units);

/// CPU reference of one texel: the blender's result for these input values, including the
/// rounding to 8 bits after each pass that an r8 target applies.
[[nodiscard]] float blend_reference(std::span<const float> values, std::span<const MaskRole> roles, int units);

/// The blended mask: a target from the resource manager (intermediate; the caller releases it),
/// or, for a single input, no target and that input's texture.
struct BlendResult {
  TargetHandle target;        ///< the result target; empty when passes == 0
  std::uint32_t texture = 0;  ///< the result's GL texture (the input's own when passes == 0)
  int passes = 0;             ///< render passes used
};

/// Blends masks on the GPU. Needs a current GL context.
class TextureBlender {
 public:
  /// `units` texture units per pass (0 = all `gl_max_units`, GL_MAX_TEXTURE_IMAGE_UNITS); an Error
  /// when units < 2 or units > gl_max_units.
  [[nodiscard]] static Result<TextureBlender> create(int gl_max_units, int units = 0);

  /// The units per pass in use.
  [[nodiscard]] int units() const { return units_; }

  /// Blends `inputs` into an r8 target of `width` × `height` from `resources` (inputs of other
  /// sizes are sampled bilinearly). The second ping-pong target goes back to the manager before
  /// returning. An Error for no inputs, a zero texture, or a failed acquire.
  [[nodiscard]] Result<BlendResult> blend(ResourceManager& resources, std::span<const BlendInput> inputs, int width,
                                          int height) const;

  /// Most image masks one multiply_into_channels() call takes.
  static constexpr int max_products = 4;
  /// Writes products of image masks into channels of an RGBA `target`, drawn full-screen: channel
  /// c becomes the product of the masks k (red, sampled at each texel's centre) with bit c of
  /// `uses[k]` set, the blend() of those masks as restrict inputs; channels no mask uses keep
  /// their texels. At most max_products masks, one `uses` entry each. An Error for a zero
  /// texture or if the shader fails to build.
  [[nodiscard]] Status multiply_into_channels(std::span<const std::uint32_t> images,
                                              std::span<const std::uint8_t> uses, const RenderTarget& target) const;

 private:
  TextureBlender() = default;
  gl::Program program_;
  // multiply_into_channels()'s programs: [every mask of the target's size][count − 1], built on first use.
  mutable gl::Program products_[2][max_products];
  gl::VertexArray empty_;
  int units_ = 0;
  int count_ = -1, unite_bits_ = -1, inverse_size_ = -1, fetch_bits_ = -1;
};

}  // namespace herd::render
