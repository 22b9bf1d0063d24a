#include "herd/anim/uv_raster.hpp"

#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

namespace herd::anim {
namespace {

// A (cells+1)² grid of vertices over [0,1]², each cell split into two triangles; interior
// vertices optionally jittered. Returns uvs and indices.
struct Grid {
  std::vector<glm::vec2> uvs;
  std::vector<std::uint32_t> indices;
};

Grid make_grid(int cells, float jitter, bool flip_alternate) {
  Grid g;
  std::uint32_t state = 12345u;
  auto next = [&state] {
    state = state * 1664525u + 1013904223u;
    return static_cast<float>(state >> 8) / static_cast<float>(1u << 24) - 0.5f;
  };
  for (int j = 0; j <= cells; ++j) {
    for (int i = 0; i <= cells; ++i) {
      glm::vec2 uv(static_cast<float>(i) / static_cast<float>(cells),
                   static_cast<float>(j) / static_cast<float>(cells));
      if (i > 0 && j > 0 && i < cells && j < cells)
        uv += glm::vec2(next(), next()) * (jitter / static_cast<float>(cells));
      g.uvs.push_back(uv);
    }
  }
  const auto row = static_cast<std::uint32_t>(cells + 1);
  for (std::uint32_t j = 0; j < static_cast<std::uint32_t>(cells); ++j) {
    for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(cells); ++i) {
      const std::uint32_t a = j * row + i;
      if (flip_alternate && (i + j) % 2 == 1) {
        // Other diagonal and clockwise winding, so both orientations meet along shared edges.
        g.indices.insert(g.indices.end(), {a, a + row, a + 1, a + 1, a + row, a + row + 1});
      } else {
        g.indices.insert(g.indices.end(), {a, a + 1, a + row + 1, a, a + row + 1, a + row});
      }
    }
  }
  return g;
}

// How many triangles cover each texel, rasterising each triangle on its own.
std::vector<int> coverage_counts(const Grid& g, int w, int h) {
  std::vector<int> count(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
  for (std::size_t t = 0; t < g.indices.size(); t += 3) {
    const UvRaster r = rasterize_uv(g.uvs, std::span(g.indices).subspan(t, 3), w, h);
    for (std::size_t i = 0; i < count.size(); ++i) count[i] += r.triangle[i] >= 0 ? 1 : 0;
  }
  return count;
}

TEST(UvRaster, TessellatedSquareCoversEveryTexelExactlyOnce) {
  // 8 cells over 32 texels: every grid vertex and every axis-aligned edge lies exactly on texel
  // centres' lines (i/8 · 32 = 4i is a texel boundary; the diagonals pass through centres).
  for (const bool flip : {false, true}) {
    const Grid g = make_grid(8, 0.0f, flip);
    const std::vector<int> count = coverage_counts(g, 32, 32);
    for (std::size_t i = 0; i < count.size(); ++i)
      ASSERT_EQ(count[i], 1) << "texel " << i << " flip " << flip;
  }
}

TEST(UvRaster, VerticesOnTexelCentresCoverEveryTexelExactlyOnce) {
  // Grid vertices exactly on texel centres: many centres fall on edges and on shared vertices.
  Grid g = make_grid(6, 0.0f, true);
  for (glm::vec2& uv : g.uvs) uv = (glm::floor(uv * 30.0f) + 0.5f) / 31.0f;
  const std::vector<int> count = coverage_counts(g, 31, 31);
  // The grid spans texel centres 0..30; those on its outer boundary belong to it only on the
  // top and left sides, every centre inside exactly once.
  for (int y = 0; y < 31; ++y) {
    for (int x = 0; x < 31; ++x) {
      const int c = count[static_cast<std::size_t>(y * 31 + x)];
      ASSERT_EQ(c, x < 30 && y < 30 ? 1 : 0) << x << "," << y;
    }
  }
}

TEST(UvRaster, JitteredMeshCoversEveryTexelExactlyOnce) {
  const Grid g = make_grid(7, 0.6f, true);
  const std::vector<int> count = coverage_counts(g, 57, 43);
  for (std::size_t i = 0; i < count.size(); ++i) ASSERT_EQ(count[i], 1) << "texel " << i;
}

TEST(UvRaster, CoversTexelCentresInsideTheTriangle) {
  const std::vector<glm::vec2> uvs = {{0.1f, 0.05f}, {0.93f, 0.4f}, {0.3f, 0.88f}};
  const std::vector<std::uint32_t> tri = {0, 1, 2};
  const int w = 40;
  const int h = 30;
  const UvRaster r = rasterize_uv(uvs, tri, w, h);
  int covered = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      // Reference inside test in doubles, away from the edges where rounding could matter.
      const double px = (x + 0.5) / w;
      const double py = (y + 0.5) / h;
      double e[3];
      for (int k = 0; k < 3; ++k) {
        const glm::dvec2 a(uvs[static_cast<std::size_t>(k)]);
        const glm::dvec2 b(uvs[static_cast<std::size_t>((k + 1) % 3)]);
        e[k] = ((b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x)) / glm::length(b - a);
      }
      const bool inside = e[0] > 1e-6 && e[1] > 1e-6 && e[2] > 1e-6;
      const bool outside = e[0] < -1e-6 || e[1] < -1e-6 || e[2] < -1e-6;
      if (inside) {
        EXPECT_TRUE(r.covered(x, y)) << x << "," << y;
        // The barycentric weights reproduce the texel centre.
        const glm::vec3 bw = r.barycentric[r.index(x, y)];
        const glm::vec2 back = bw.x * uvs[0] + bw.y * uvs[1] + bw.z * uvs[2];
        EXPECT_NEAR(back.x, px, 1e-4);
        EXPECT_NEAR(back.y, py, 1e-4);
        EXPECT_NEAR(bw.x + bw.y + bw.z, 1.0f, 1e-5f);
        ++covered;
      }
      if (outside) {
        EXPECT_FALSE(r.covered(x, y)) << x << "," << y;
      }
    }
  }
  EXPECT_GT(covered, 300);
}

TEST(UvRaster, WindingDoesNotMatter) {
  const std::vector<glm::vec2> uvs = {{0.1f, 0.1f}, {0.9f, 0.2f}, {0.4f, 0.8f}};
  const std::vector<std::uint32_t> ccw = {0, 1, 2};
  const std::vector<std::uint32_t> cw = {0, 2, 1};
  const UvRaster a = rasterize_uv(uvs, ccw, 33, 33);
  const UvRaster b = rasterize_uv(uvs, cw, 33, 33);
  EXPECT_EQ(a.triangle, b.triangle);
  for (std::size_t i = 0; i < a.barycentric.size(); ++i) {
    EXPECT_NEAR(a.barycentric[i].x, b.barycentric[i].x, 1e-6f);
    EXPECT_NEAR(a.barycentric[i].y, b.barycentric[i].z, 1e-6f);  // vertices 1 and 2 swapped
  }
}

TEST(UvRaster, DegenerateAndOffGridTrianglesAreSafe) {
  const std::vector<glm::vec2> uvs = {{0.2f, 0.2f},   {0.5f, 0.5f},   {0.8f, 0.8f},    // collinear
                                      {-3.0f, -3.0f}, {-1.0f, -3.0f}, {-2.0f, -1.0f},  // off the grid
                                      {-1e9f, 0.5f},  {1e9f, 0.4f},   {0.5f, 1e9f}};   // absurdly large
  const std::vector<std::uint32_t> idx = {0, 1, 2, 3, 4, 5};
  const UvRaster r = rasterize_uv(uvs, idx, 16, 16);
  for (const std::int32_t t : r.triangle) EXPECT_EQ(t, -1);
  const std::vector<std::uint32_t> huge = {6, 7, 8};
  const UvRaster big = rasterize_uv(uvs, huge, 16, 16);
  int covered = 0;
  for (const std::int32_t t : big.triangle) covered += t == 0 ? 1 : 0;
  EXPECT_GT(covered, 0);  // clamped, not overflowed: the middle of the grid is inside
}

TEST(UvRaster, LaterTriangleWinsWhereTheyOverlap) {
  const std::vector<glm::vec2> uvs = {{0.0f, 0.0f}, {1.0f, 0.0f}, {0.0f, 1.0f}};
  const std::vector<std::uint32_t> idx = {0, 1, 2, 0, 2, 1};
  const UvRaster r = rasterize_uv(uvs, idx, 8, 8);
  EXPECT_EQ(r.triangle[r.index(1, 1)], 1);
  EXPECT_EQ(r.triangle[r.index(7, 7)], -1);
}

}  // namespace
}  // namespace herd::anim
