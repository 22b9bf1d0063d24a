#pragma once
// herd's own bitmap font, 5 x 7 cells a glyph (digits, capitals, a few symbols; lower case is
// drawn as capitals, anything else as '?'), and the clipped pixel writes the font and the chart
// (plot.hpp) both draw with, into RGBA8 images.

#include <string_view>

#include "herd/anim/model.hpp"

namespace herd::scenes {

/// An 8-bit RGB colour.
struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  friend bool operator==(Rgb, Rgb) = default;
};

/// A glyph's cells; glyphs are set one blank cell apart.
inline constexpr int glyph_width = 5;
inline constexpr int glyph_height = 7;

/// Sets pixel (x, y) of an RGBA8 image to `colour`, opaque; nothing outside the image.
void put_pixel(anim::Image& image, int x, int y, Rgb colour);

/// Width in pixels of `text` in the bitmap font at `scale` (each glyph 5 × 7 cells plus a gap).
[[nodiscard]] int text_width(std::string_view text, int scale);
/// Draws `text` with its top-left corner at (x, y), clipped to the image (RGBA8).
void draw_text(anim::Image& image, int x, int y, std::string_view text, Rgb colour, int scale);

}  // namespace herd::scenes
