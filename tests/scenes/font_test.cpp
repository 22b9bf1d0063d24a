#include "font.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace herd::scenes {
namespace {

Rgb pixel(const anim::Image& image, int x, int y) {
  const std::size_t i =
      (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x)) * 4;
  return {image.pixels[i], image.pixels[i + 1], image.pixels[i + 2]};
}

TEST(Font, TextIsDrawnFromTheBitmapFont) {
  anim::Image image;
  image.width = 40;
  image.height = 20;
  image.channels = 4;
  image.pixels.assign(40u * 20u * 4u, 255);
  EXPECT_EQ(text_width("", 1), 0);
  EXPECT_EQ(text_width("1", 1), 5);
  EXPECT_EQ(text_width("10", 2), 22);
  draw_text(image, 0, 0, "1", {0, 0, 0}, 1);
  // "1": the stem in column 2 on every row, the base across columns 1..3.
  for (int y = 0; y < 7; ++y) EXPECT_EQ(pixel(image, 2, y), (Rgb{0, 0, 0})) << y;
  for (int x = 1; x <= 3; ++x) EXPECT_EQ(pixel(image, x, 6), (Rgb{0, 0, 0})) << x;
  EXPECT_EQ(pixel(image, 0, 3), (Rgb{255, 255, 255}));
  EXPECT_EQ(pixel(image, 4, 3), (Rgb{255, 255, 255}));
  // Lower case is drawn as capitals; unknown characters as '?'; text is clipped, not overrun.
  anim::Image upper = image;
  anim::Image lower = image;
  draw_text(upper, 10, 0, "MB", {0, 0, 0}, 1);
  draw_text(lower, 10, 0, "mb", {0, 0, 0}, 1);
  EXPECT_EQ(upper.pixels, lower.pixels);
  anim::Image unknown = image;
  anim::Image question = image;
  draw_text(unknown, 10, 0, "~", {0, 0, 0}, 1);
  draw_text(question, 10, 0, "?", {0, 0, 0}, 1);
  EXPECT_EQ(unknown.pixels, question.pixels);
  EXPECT_NE(unknown.pixels, image.pixels);
  // Clipped: text running off the right and bottom edges leaves exactly what the same text
  // drawn on a larger picture shows of that corner (no pixel wraps into the next row).
  anim::Image larger{"larger", 80, 40, 4, std::vector<std::uint8_t>(80u * 40u * 4u, 255)};
  for (int y = 0; y < 20; ++y) {
    std::copy_n(image.pixels.begin() + y * 40 * 4, 40 * 4, larger.pixels.begin() + y * 80 * 4);
  }
  draw_text(image, 35, 15, "WWWW", {0, 0, 0}, 3);
  draw_text(larger, 35, 15, "WWWW", {0, 0, 0}, 3);
  EXPECT_EQ(pixel(image, 35, 15), (Rgb{0, 0, 0}));  // the first W's top-left cell
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 40; ++x) ASSERT_EQ(pixel(image, x, y), pixel(larger, x, y)) << x << ", " << y;
  }
}

}  // namespace
}  // namespace herd::scenes
