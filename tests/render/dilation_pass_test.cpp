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
      const bool bar =
          std::abs(static_cast<float>(x) - 0.6f * size - 0.3f * y) < 1.5f && y > 8 && y < size - 12;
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
      for (int c = 0; c < 4; ++c)
        ASSERT_EQ(out->pixels[4 * i + c], image.pixels[4 * i + c]) << "chart texel " << i;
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

TEST(DilationMapCpu, EveryMarginTexelTakesItsNearestCoveredTexel) {
  constexpr int margin = 3;
  const anim::Image image = charts_image(48);
  auto map = DilationMap::compute(image, margin);
  ASSERT_TRUE(map.has_value()) << map.error().message;
  EXPECT_EQ(map->texture(), 0u);
  const std::vector<int> d = distance_to_charts(image);
  const int n = image.width;
  const auto covered = [&](int x, int y) {
    return image.pixels[4 * (static_cast<std::size_t>(y) * n + x) + 3] >= 128;
  };
  std::size_t margin_texels = 0;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * n + x;
      const long source = map->source(x, y);
      if (d[i] == 0) {
        ASSERT_EQ(source, static_cast<long>(i)) << "a chart texel keeps its own colour";
        continue;
      }
      if (d[i] > margin) {
        ASSERT_EQ(source, -1) << "texel " << i << " beyond the margin";
        continue;
      }
      ++margin_texels;
      ASSERT_GE(source, 0) << "texel " << i << " within the margin";
      const int sx = static_cast<int>(source % n);
      const int sy = static_cast<int>(source / n);
      ASSERT_TRUE(covered(sx, sy));
      const int d2 = (sx - x) * (sx - x) + (sy - y) * (sy - y);
      for (int qy = std::max(0, y - margin); qy <= std::min(n - 1, y + margin); ++qy) {
        for (int qx = std::max(0, x - margin); qx <= std::min(n - 1, x + margin); ++qx) {
          if (!covered(qx, qy)) continue;
          ASSERT_LE(d2, (qx - x) * (qx - x) + (qy - y) * (qy - y)) << "texel " << i;
        }
      }
    }
  }
  EXPECT_EQ(map->filled(), margin_texels);
  EXPECT_GT(margin_texels, 300u);
  // Applied to the image: the margin filled from the charts, the charts untouched.
  const anim::Image out = map->apply(image);
  for (std::size_t i = 0; i < d.size(); ++i) {
    EXPECT_EQ(out.pixels[4 * i + 3] >= 128, d[i] <= margin) << "texel " << i;
    if (d[i] == 0) {
      for (int c = 0; c < 4; ++c) ASSERT_EQ(out.pixels[4 * i + c], image.pixels[4 * i + c]);
    }
  }
  EXPECT_FALSE(DilationMap::compute(anim::Image{}, margin).has_value());
  EXPECT_FALSE(DilationMap::compute(image, -1).has_value());
}

TEST(DilationMapCpu, EqualsTheIterativeMeanWhereTheChartsAreOneColour) {
  // Each chart one colour: the mean of covered neighbours and the nearest covered texel agree
  // wherever one chart alone is within the margin.
  constexpr int size = 64;
  constexpr int margin = default_dilation_iterations;
  anim::Image image = charts_image(size);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      std::uint8_t* p = &image.pixels[4 * (static_cast<std::size_t>(y) * size + x)];
      const bool left = x < size / 2;
      p[0] = left ? 200 : 30;
      p[1] = left ? 120 : 60;
      p[2] = left ? 40 : 220;
    }
  }
  const anim::Image iterative = dilate_reference(image, margin);
  auto map = DilationMap::compute(image, margin);
  ASSERT_TRUE(map.has_value());
  const anim::Image gathered = map->apply(image);
  int compared = 0;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * size + x;
      bool left = false, right = false;
      for (int qy = std::max(0, y - 2 * margin); qy <= std::min(size - 1, y + 2 * margin); ++qy) {
        for (int qx = std::max(0, x - 2 * margin); qx <= std::min(size - 1, x + 2 * margin); ++qx) {
          if (image.pixels[4 * (static_cast<std::size_t>(qy) * size + qx) + 3] < 128) continue;
          (qx < size / 2 ? left : right) = true;
        }
      }
      if (left && right) continue;
      ++compared;
      for (int c = 0; c < 4; ++c)
        ASSERT_LE(std::abs(gathered.pixels[4 * i + c] - iterative.pixels[4 * i + c]), 1) << i;
    }
  }
  EXPECT_GT(compared, size * size / 4);
}

TEST(DilationMapCpu, LiveTilesSplitIntoInteriorEdgeAndMarginTiles) {
  constexpr int size = 96;
  constexpr int tile = 16;
  anim::Image image = charts_image(size);
  // A solid block as well, so that some tiles lie wholly inside a chart.
  for (int y = 40; y < 90; ++y) {
    for (int x = 8; x < 60; ++x) image.pixels[4 * (static_cast<std::size_t>(y) * size + x) + 3] = 255;
  }
  auto map = DilationMap::compute(image, default_dilation_iterations);
  ASSERT_TRUE(map.has_value());
  std::size_t expected[3] = {0, 0, 0};
  for (int ty = 0; ty < size / tile; ++ty) {
    for (int tx = 0; tx < size / tile; ++tx) {
      int covered = 0;
      int filled = 0;
      for (int y = ty * tile; y < (ty + 1) * tile; ++y) {
        for (int x = tx * tile; x < (tx + 1) * tile; ++x) {
          const long from = map->source(x, y);
          if (from == static_cast<long>(y) * size + x) {
            ++covered;
          } else if (from >= 0) {
            ++filled;
          }
        }
      }
      if (covered == tile * tile) {
        ++expected[0];
      } else if (covered > 0) {
        ++expected[1];
      } else if (filled > 0) {
        ++expected[2];
      }
    }
  }
  using Kind = DilationMap::TileKind;
  EXPECT_EQ(map->live_tiles(Kind::interior), expected[0]);
  EXPECT_EQ(map->live_tiles(Kind::edge), expected[1]);
  EXPECT_EQ(map->live_tiles(Kind::margin), expected[2]);
  EXPECT_GT(expected[0], 0u);
  EXPECT_GT(expected[1], 0u);
  EXPECT_GT(expected[2], 0u);
  EXPECT_EQ(map->live_tiles(), expected[0] + expected[1] + expected[2]);
}

}  // namespace
}  // namespace herd::render
