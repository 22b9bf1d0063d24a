#pragma once
// PSNR over a frame's horses (shared by the render, systems and scenes tests): how alike two
// frames of one scene are where the horses are, not over the sky and grass around them.

#include <cmath>
#include <cstddef>

#include "herd/anim/model.hpp"

namespace herd::testing {

/// Which pixels are the horses': those where the first frame differs from the stage (the frame
/// without horses), or those where either frame does (a horse missing from one still counts).
enum class HorsePixels { of_first, of_either };

/// PSNR of RGB between `a` and `b` (RGBA8 frames of one size) over the horses' pixels, found
/// against `stage`; `pixels` gets their number. 99 when the pixels are identical, 0 when there
/// are none.
inline double horse_psnr(const anim::Image& a, const anim::Image& b, const anim::Image& stage,
                         HorsePixels which, std::size_t& pixels) {
  double squared = 0.0;
  pixels = 0;
  for (std::size_t i = 0; i + 3 < a.pixels.size(); i += 4) {
    bool horse = false;
    for (std::size_t c = 0; c < 3; ++c) {
      horse = horse || a.pixels[i + c] != stage.pixels[i + c] ||
              (which == HorsePixels::of_either && b.pixels[i + c] != stage.pixels[i + c]);
    }
    if (!horse) continue;
    ++pixels;
    for (std::size_t c = 0; c < 3; ++c) {
      const double d = static_cast<double>(a.pixels[i + c]) - static_cast<double>(b.pixels[i + c]);
      squared += d * d;
    }
  }
  if (pixels == 0) return 0.0;
  return squared == 0.0 ? 99.0
                        : 10.0 * std::log10(255.0 * 255.0 * 3.0 * static_cast<double>(pixels) / squared);
}

}  // namespace herd::testing
