#pragma once
// Pass (e): the mip chain of a variation texture, by a box filter of our own in compute shaders
// instead of glGenerateTextureMipmap: three levels per dispatch (each invocation reduces an 8 × 8
// block), four in the last, so a 1024² chain takes 3 dispatches instead of 10 render passes.

#include <array>

#include "herd/anim/result.hpp"
#include "herd/render/gl.hpp"
#include "herd/render/resource_manager.hpp"

namespace herd::render {

/// Fills the mip levels of RGBA8 targets. Needs a current GL context.
class MipmapPass {
 public:
  /// Compiles the compute shaders; an Error carries the compiler's message.
  [[nodiscard]] static Result<MipmapPass> create();

  /// Fills levels 1 and below of `target` (RGBA8, mipmapped) from level 0: every texel is the
  /// mean of the 2 × 2 texels above it, rounded half up to 8 bits (alpha too: a texel is opaque
  /// only where its whole footprint is). Square power-of-two targets take the compute path; any
  /// other size goes to glGenerateTextureMipmap. Deterministic; the levels are ready for
  /// sampling and reading back when it returns (memory barriers issued).
  void generate(const RenderTarget& target) const;

  /// Dispatches generate() issues for `target` (0 when it falls back or has no levels to fill).
  [[nodiscard]] static int dispatches(const RenderTarget& target);

 private:
  MipmapPass() = default;
  std::array<gl::Program, 4> programs_;  // 1 to 4 levels per dispatch
};

}  // namespace herd::render
