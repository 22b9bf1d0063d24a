#include "herd/render/dilation_pass.hpp"

#include <cmath>
#include <cstdlib>

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include "herd/render/image_io.hpp"
#include "pass_test_support.hpp"

namespace herd::render {
namespace {

using testing::PassTest;
using testing::random_image;

// Random colours; alpha 255 on two charts (a disc and a thin slanted bar), 0 elsewhere.
anim::Image charts_image(int size) {
  anim::Image image = random_image(size, size, 4, 21);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const float dx = static_cast<float>(x) - 0.3f * size;
      const float dy = static_cast<float>(y) - 0.35f * size;
      const bool disc = dx * dx + dy * dy < 0.04f * size * size;
      const bool bar = std::abs(static_cast<float>(x) - 0.6f * size - 0.3f * y) < 1.5f && y > 8 && y < size - 12;
      image.pixels[4 * (static_cast<std::size_t>(y) * size + x) + 3] = (disc || bar) ? 255 : 0;
    }
  }
  return image;
}

// Chebyshev distance from each texel to the nearest covered texel (brute force).
std::vector<int> distance_to_charts(const anim::Image& image) {
  const int n = image.width;
  std::vector<int> d(static_cast<std::size_t>(n) * n, 1 << 20);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      if (image.pixels[4 * (static_cast<std::size_t>(y) * n + x) + 3] < 128) continue;
      for (int qy = std::max(0, y - 12); qy < std::min(n, y + 13); ++qy) {
        for (int qx = std::max(0, x - 12); qx < std::min(n, x + 13); ++qx) {
          int& v = d[static_cast<std::size_t>(qy) * n + qx];
          v = std::min(v, std::max(std::abs(qx - x), std::abs(qy - y)));
        }
      }
    }
  }
  return d;
}

TEST(DilationReference, FillsTheMarginAndKeepsCharts) {
  const anim::Image image = charts_image(48);
  const anim::Image out = dilate_reference(image, 3);
  const std::vector<int> d = distance_to_charts(image);
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d[i] == 0) {
      for (int c = 0; c < 4; ++c) ASSERT_EQ(out.pixels[4 * i + c], image.pixels[4 * i + c]);
    }
    EXPECT_EQ(out.pixels[4 * i + 3] >= 128, d[i] <= 3) << "texel " << i;
  }
}

class DilationGpu : public PassTest {};

TEST_F(DilationGpu, FillsEveryTexelWithinTheMarginAndChangesNoChartTexel) {
  constexpr int size = 96;
  const int iterations = default_dilation_iterations;
  const anim::Image image = charts_image(size);
  auto a = resources().acquire({size, size, TextureFormat::rgba8, false});
  auto b = resources().acquire({size, size, TextureFormat::rgba8, false});
  ASSERT_TRUE(a && b);
  const RenderTarget& ta = *resources().get(*a);
  const RenderTarget& tb = *resources().get(*b);
  glTextureSubImage2D(ta.texture, 0, 0, 0, size, size, GL_RGBA, GL_UNSIGNED_BYTE, image.pixels.data());
  const int ended = DilationPass::create()->run(ta, tb, iterations);
  EXPECT_EQ(ended, iterations % 2);
  auto out = read_texture(ended == 0 ? ta.texture : tb.texture, 4);
  ASSERT_TRUE(out.has_value());
  resources().release(*a);
  resources().release(*b);

  const std::vector<int> d = distance_to_charts(image);
  const anim::Image expected = dilate_reference(image, iterations);
  int margin = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d[i] == 0) {
      for (int c = 0; c < 4; ++c) ASSERT_EQ(out->pixels[4 * i + c], image.pixels[4 * i + c]) << "chart texel " << i;
    } else if (d[i] <= iterations) {
      ++margin;
      ASSERT_EQ(out->pixels[4 * i + 3], 255) << "uncovered texel " << i << " within the margin";
      for (int c = 0; c < 3; ++c) {
        ASSERT_LE(std::abs(out->pixels[4 * i + c] - expected.pixels[4 * i + c]), 2) << "texel " << i;
      }
    } else {
      ASSERT_EQ(out->pixels[4 * i + 3], 0) << "texel " << i << " beyond the margin";
    }
  }
  EXPECT_GT(margin, 1000);
}

TEST_F(DilationGpu, TilesGiveTheSameResultForLessWork) {
  constexpr int size = 96;
  const int iterations = default_dilation_iterations;
  const anim::Image image = charts_image(size);
  auto tiles = DilationTiles::create(image, iterations, 16);
  ASSERT_TRUE(tiles.has_value()) << tiles.error().message;
  EXPECT_GT(tiles->tile_count(), 0u);
  EXPECT_LT(tiles->tile_count(), 36u);  // of 6 × 6
  auto pass = DilationPass::create();
  ASSERT_TRUE(pass.has_value());
  anim::Image results[2];
  for (int tiled = 0; tiled < 2; ++tiled) {
    auto a = resources().acquire({size, size, TextureFormat::rgba8, false});
    auto b = resources().acquire({size, size, TextureFormat::rgba8, false});
    ASSERT_TRUE(a && b);
    const RenderTarget& ta = *resources().get(*a);
    const RenderTarget& tb = *resources().get(*b);
    glTextureSubImage2D(ta.texture, 0, 0, 0, size, size, GL_RGBA, GL_UNSIGNED_BYTE, image.pixels.data());
    // The spare holds stale pixels: the tiled run must not depend on them.
    const anim::Image junk = random_image(size, size, 4, 99);
    glTextureSubImage2D(tb.texture, 0, 0, 0, size, size, GL_RGBA, GL_UNSIGNED_BYTE, junk.pixels.data());
    const int ended = pass->run(ta, tb, iterations, tiled ? &*tiles : nullptr);
    auto out = read_texture(ended == 0 ? ta.texture : tb.texture, 4);
    ASSERT_TRUE(out.has_value());
    results[tiled] = std::move(out).value();
    resources().release(*a);
    resources().release(*b);
  }
  EXPECT_EQ(results[0].pixels, results[1].pixels);
  EXPECT_FALSE(DilationTiles::create(anim::Image{}, iterations).has_value());
}

}  // namespace
}  // namespace herd::render
