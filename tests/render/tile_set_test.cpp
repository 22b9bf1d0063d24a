#include "herd/render/tile_set.hpp"

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace herd::render {
namespace {

// A random set on a grid of `tiles_x` × `tiles_y` tiles of 4 texels (the last column and row cut).
TileSet random_set(int tiles_x, int tiles_y, unsigned seed, double density) {
  TileSet set(tiles_x * 4 - 1, tiles_y * 4 - 2, 4);
  std::mt19937 random(seed);
  std::bernoulli_distribution in(density);
  for (int ty = 0; ty < set.tiles_y(); ++ty) {
    for (int tx = 0; tx < set.tiles_x(); ++tx) {
      if (in(random)) set.add_texels(tx * 4, ty * 4, tx * 4 + 1, ty * 4 + 1);
    }
  }
  return set;
}

TEST(TileSet, TexelRectanglesMarkTheTilesTheyMeetClipped) {
  TileSet set(30, 20, 8);  // 4 × 3 tiles, the last ones cut
  EXPECT_EQ(set.tiles_x(), 4);
  EXPECT_EQ(set.tiles_y(), 3);
  EXPECT_EQ(set.count(), 0u);
  set.add_texels(7, 7, 9, 8);  // meets tiles (0, 0) and (1, 0)
  EXPECT_TRUE(set.contains(0, 0));
  EXPECT_TRUE(set.contains(1, 0));
  EXPECT_FALSE(set.contains(1, 1));
  set.add_texels(-5, 18, 100, 40);  // clipped: the whole last row
  EXPECT_EQ(set.count(), 6u);
  set.add_texels(10, 10, 10, 12);  // empty
  EXPECT_EQ(set.count(), 6u);
  EXPECT_FALSE(set.contains(-1, 0));
  EXPECT_FALSE(set.contains(4, 2));
  EXPECT_EQ(TileSet(30, 20, 8, true).count(), 12u);
  TileSet other(30, 20, 8);
  other.add_texels(0, 0, 30, 8);
  set.intersect(other);
  EXPECT_EQ(set.count(), 2u);
}

TEST(TileSet, GrownAndShrunkAreTheChebyshevDilationAndErosion) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const TileSet set = random_set(13, 9, seed, seed % 2 == 0 ? 0.15 : 0.8);
    for (int reach : {0, 1, 2}) {
      const TileSet grown = set.grown(reach);
      const TileSet shrunk = set.shrunk(reach);
      for (int ty = 0; ty < set.tiles_y(); ++ty) {
        for (int tx = 0; tx < set.tiles_x(); ++tx) {
          bool any = false;
          bool every = true;
          for (int dy = -reach; dy <= reach; ++dy) {
            for (int dx = -reach; dx <= reach; ++dx) {
              const int x = tx + dx, y = ty + dy;
              if (x < 0 || y < 0 || x >= set.tiles_x() || y >= set.tiles_y()) continue;  // past the edge
              any = any || set.contains(x, y);
              every = every && set.contains(x, y);
            }
          }
          ASSERT_EQ(grown.contains(tx, ty), any)
              << "seed " << seed << " reach " << reach << " at " << tx << ", " << ty;
          ASSERT_EQ(shrunk.contains(tx, ty), every)
              << "seed " << seed << " reach " << reach << " at " << tx << ", " << ty;
        }
      }
    }
  }
}

// Every texel of a `size`² grid whose centre reads image texel (ix, iy) of an `n`² image, as a
// GPU reads it: fetched when the sizes agree, else sampled bilinearly (clamped to the edge).
bool reads(int x, int y, int ix, int iy, int size, int n) {
  if (size == n) return x == ix && y == iy;
  const auto footprint = [&](int t, int i) {
    const double p = (t + 0.5) * n / size - 0.5;
    const int lo = std::clamp(static_cast<int>(std::floor(p)), 0, n - 1);
    const int hi = std::clamp(static_cast<int>(std::floor(p)) + 1, 0, n - 1);
    return i == lo || i == hi;
  };
  return footprint(x, ix) && footprint(y, iy);
}

TEST(TileSet, NonZeroAndFullHoldEveryTileThatReadsSuchTexels) {
  for (const auto& [size, n] : std::vector<std::pair<int, int>>{{32, 32}, {32, 64}, {64, 32}, {48, 40}}) {
    std::vector<std::uint8_t> red(static_cast<std::size_t>(n) * n, 255);
    std::mt19937 random(static_cast<unsigned>(size * 100 + n));
    std::uniform_int_distribution<int> at(0, n / 4);
    // Zeros in the bottom half, a few grey texels in the top left corner.
    for (std::size_t i = static_cast<std::size_t>(n) * (n / 2); i < red.size(); ++i) red[i] = 0;
    for (int k = 0; k < 5; ++k) red[static_cast<std::size_t>(at(random)) * n + at(random)] = 128;
    TileSet non_zero(size, size, 8);
    non_zero.add_non_zero(red.data(), n, n);
    TileSet full(size, size, 8, true);
    full.keep_full(red.data(), n, n);
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        bool reads_non_zero = false;
        bool reads_not_full = false;
        for (int iy = 0; iy < n; ++iy) {
          for (int ix = 0; ix < n; ++ix) {
            if (!reads(x, y, ix, iy, size, n)) continue;
            const std::uint8_t v = red[static_cast<std::size_t>(iy) * n + ix];
            reads_non_zero = reads_non_zero || v != 0;
            reads_not_full = reads_not_full || v != 255;
          }
        }
        if (reads_non_zero) {
          ASSERT_TRUE(non_zero.contains(x / 8, y / 8)) << size << " from " << n << " at " << x << ", " << y;
        }
        if (reads_not_full) {
          ASSERT_FALSE(full.contains(x / 8, y / 8)) << size << " from " << n << " at " << x << ", " << y;
        }
      }
    }
    // Conservative, not everything: the zeros leave tiles out, and full tiles remain.
    EXPECT_LT(non_zero.count(), static_cast<std::size_t>(non_zero.tiles_x() * non_zero.tiles_y()));
    EXPECT_GT(full.count(), 0u);
  }
}

TEST(TileRects, CoverTheSetOnceWithRunsStackedIntoRectangles) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const TileSet set = random_set(17, 11, seed, 0.6);
    const TileRects rects = set.rects();
    std::vector<int> covered(static_cast<std::size_t>(set.width()) * set.height(), 0);
    for (const TexelRect& r : rects.rects()) {
      for (int y = r.y0; y < r.y1; ++y) {
        for (int x = r.x0; x < r.x1; ++x) ++covered[static_cast<std::size_t>(y) * set.width() + x];
      }
    }
    std::size_t texels = 0;
    for (int y = 0; y < set.height(); ++y) {
      for (int x = 0; x < set.width(); ++x) {
        const int expected = set.contains(x / 4, y / 4) ? 1 : 0;
        ASSERT_EQ(covered[static_cast<std::size_t>(y) * set.width() + x], expected) << "seed " << seed;
        texels += static_cast<std::size_t>(expected);
      }
    }
    EXPECT_EQ(rects.texels(), texels);
  }
  // A block of identical runs is one rectangle; a gap or a different span starts another.
  TileRects rects(64, 64, 8);
  rects.add_run(0, 1, 4);
  rects.add_run(1, 1, 4);
  rects.add_run(2, 1, 4);
  rects.add_run(2, 5, 6);
  rects.add_run(3, 1, 3);
  rects.add_run(5, 1, 3);
  ASSERT_EQ(rects.rects().size(), 4u);
  EXPECT_EQ(rects.rects()[0], (TexelRect{8, 0, 32, 24}));
  EXPECT_EQ(rects.rects()[1], (TexelRect{40, 16, 48, 24}));
  EXPECT_EQ(rects.rects()[2], (TexelRect{8, 24, 24, 32}));
  EXPECT_EQ(rects.rects()[3], (TexelRect{8, 40, 24, 48}));
}

}  // namespace
}  // namespace herd::render
